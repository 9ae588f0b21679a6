#include "image.hpp"

#include <stdexcept>
#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

namespace rl::render::test {

std::array<int, 3> Image::at(int x, int y) const {
  const auto* p = &data[(static_cast<std::size_t>(y) * width + x) * channels];
  return {p[0], p[1], p[2]};
}

int Image::count(int x0, int y0, int x1, int y1,
                 const std::function<bool(int, int, int)>& pred) const {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(width, x1); ++x) {
      const auto c = at(x, y);
      if (pred(c[0], c[1], c[2])) ++n;
    }
  return n;
}

Image load_png(const std::string& path) {
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a PNG");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  Image out;
  int dims[3];
  img->GetDimensions(dims);
  out.width = dims[0];
  out.height = dims[1];
  out.channels = img->GetNumberOfScalarComponents();
  out.data.resize(static_cast<std::size_t>(out.width) * out.height * out.channels);
  const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
  // VTK images start at the bottom row; flip so y grows downwards like the viewed picture.
  const std::size_t row = static_cast<std::size_t>(out.width) * out.channels;
  for (int y = 0; y < out.height; ++y)
    std::copy(src + (out.height - 1 - y) * row, src + (out.height - y) * row,
              out.data.begin() + static_cast<std::ptrdiff_t>(y * row));
  return out;
}

} // namespace rl::render::test
