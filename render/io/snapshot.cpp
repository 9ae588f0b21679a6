#include "render/io/snapshot.hpp"

#include <filesystem>
#include <stdexcept>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace rl::render {
namespace {

template <class Reader> void read_checked(Reader* reader, const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": file does not exist");
  if (!reader->CanReadFile(path.c_str()))
    throw std::runtime_error(path + ": not a readable VTK XML file of the expected kind");
  reader->SetFileName(path.c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0)
    throw std::runtime_error(path + ": VTK reader failed (error code " +
                             std::to_string(reader->GetErrorCode()) + ")");
}

} // namespace

vtkSmartPointer<vtkUnstructuredGrid> read_particles(const std::string& path,
                                                    const std::vector<std::string>& required) {
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  read_checked(reader.Get(), path);
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  auto* pd = grid->GetPointData();
  std::vector<std::string> need = required;
  need.insert(need.begin(), "radius");
  for (const auto& name : need) {
    auto* a = pd->GetArray(name.c_str());
    if (!a) throw std::runtime_error(path + ": point data has no array '" + name + "'");
    if (a->GetNumberOfTuples() != grid->GetNumberOfPoints())
      throw std::runtime_error(path + ": point array '" + name + "' has " +
                               std::to_string(a->GetNumberOfTuples()) + " tuples for " +
                               std::to_string(grid->GetNumberOfPoints()) + " points");
  }
  return grid;
}

vtkSmartPointer<vtkPolyData> read_contacts(const std::string& path) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  read_checked(reader.Get(), path);
  vtkSmartPointer<vtkPolyData> pd = reader->GetOutput();
  if (!pd->GetCellData()->GetArray("normal_force"))
    throw std::runtime_error(path + ": cell data has no array 'normal_force'");
  return pd;
}

vtkSmartPointer<vtkPolyData> read_fluid(const std::string& path) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  read_checked(reader.Get(), path);
  vtkSmartPointer<vtkPolyData> pd = reader->GetOutput();
  if (!pd->GetCellData()->GetArray("pressure"))
    throw std::runtime_error(path + ": cell data has no array 'pressure'");
  return pd;
}

double snapshot_time(vtkDataSet* data, double fallback) {
  auto* fd = data->GetFieldData();
  auto* a = fd ? fd->GetArray("TIME") : nullptr;
  if (!a || a->GetNumberOfTuples() < 1) return fallback;
  return a->GetComponent(0, 0);
}

} // namespace rl::render
