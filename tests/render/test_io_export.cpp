// Run-directory reading and the ParaView files render/export writes, read back through VTK.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>

#include "fixture.hpp"
#include "render/export/vtp_export.hpp"
#include "render/io/history.hpp"
#include "render/io/run_dir.hpp"
#include "render/io/snapshot.hpp"

using namespace rl::render;
using namespace rl::render::test;

namespace {

vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  EXPECT_TRUE(r->CanReadFile(path.c_str())) << path;
  r->SetFileName(path.c_str());
  r->Update();
  return r->GetOutput();
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

} // namespace

TEST(RenderIO, PvdListsTheSnapshotsWithTimes) {
  FixtureOptions fo;
  fo.target_particles = 300;
  const Fixture fx = write_fixture("io_pvd", fo);
  const auto snaps = read_pvd(fx.dir + "/particles.pvd");
  ASSERT_EQ(snaps.size(), fx.vtu.size());
  for (std::size_t i = 0; i < snaps.size(); ++i) {
    EXPECT_EQ(std::filesystem::path(snaps[i].vtu), std::filesystem::path(fx.vtu[i]));
    EXPECT_NEAR(snaps[i].time, fx.times[i], 1e-9);
    EXPECT_TRUE(std::filesystem::exists(snaps[i].contacts)) << snaps[i].contacts;
  }
}

TEST(RenderIO, ParticleSnapshotHasTheSpecArrays) {
  FixtureOptions fo;
  fo.target_particles = 300;
  const Fixture fx = write_fixture("io_vtu", fo);
  auto g = read_particles(fx.vtu.back(), {"id", "material", "velocity", "angular_velocity",
                                          "displacement", "force", "coordination"});
  EXPECT_EQ(static_cast<std::size_t>(g->GetNumberOfPoints()), fx.particles);
  EXPECT_EQ(static_cast<std::size_t>(g->GetNumberOfCells()), fx.particles);
  EXPECT_EQ(g->GetPointData()->GetArray("displacement")->GetNumberOfComponents(), 3);
  EXPECT_NEAR(snapshot_time(g, -1.0), fx.times.back(), 1e-12);
}

TEST(RenderIO, MissingArrayAndFileAreNamed) {
  FixtureOptions fo;
  fo.target_particles = 100;
  const Fixture fx = write_fixture("io_errors", fo);
  EXPECT_NE(message_of([&] { read_particles(fx.vtu[0], {"temperature"}); }).find("'temperature'"),
            std::string::npos);
  EXPECT_NE(message_of([&] { read_particles(fx.dir + "/nope.vtu"); }).find("nope.vtu"),
            std::string::npos);
  EXPECT_NE(message_of([&] { read_pvd(fx.dir + "/nothing.pvd"); }).find("nothing.pvd"),
            std::string::npos);
}

TEST(RenderIO, BadCrackRowNamesLineAndColumn) {
  const std::string dir = scratch_dir("io_badcracks");
  std::ofstream(dir + "/cracks.csv")
      << "time,x,y,z,nx,ny,nz,radius,mode,family,model,particle_a,particle_b\n"
      << "0,0,0,0,0,0,1,0.001,tensile,matrix,pb,1,2\n"
      << "0,0,0,0,0,0,1,0.001,sliding,matrix,pb,1,2\n";
  const std::string m = message_of([&] { read_cracks(dir + "/cracks.csv"); });
  EXPECT_NE(m.find("cracks.csv:3"), std::string::npos) << m;
  EXPECT_NE(m.find("'mode'"), std::string::npos) << m;
  std::ofstream(dir + "/c2.csv") << "time,x\n1,abc\n";
  const std::string m2 = message_of([&] { read_cracks(dir + "/c2.csv"); });
  EXPECT_NE(m2.find("missing column 'y'"), std::string::npos) << m2;
}

TEST(RenderIO, WallsFromSummary) {
  const std::string dir = scratch_dir("io_walls");
  std::ofstream(dir + "/summary.json")
      << R"({"walls": [{"type": "cylinder", "point": [0,0,0.05], "axis": [0,0,1],
             "radius": 0.025, "half_length": 0.05},
            {"type": "plane", "point": [0,0,0], "normal": [0,0,1]}]})";
  const RunSummary s = read_summary(dir + "/summary.json");
  ASSERT_EQ(s.walls.size(), 2u);
  EXPECT_EQ(s.walls[0].type, Wall::Type::Cylinder);
  EXPECT_DOUBLE_EQ(s.walls[0].radius, 0.025);
  std::ofstream(dir + "/bad.json") << R"({"walls": [{"type": "cylinder", "point": [0,0,0]}]})";
  const std::string m = message_of([&] { read_summary(dir + "/bad.json"); });
  EXPECT_NE(m.find("walls[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("'axis'"), std::string::npos) << m;
}

TEST(RenderIO, HistoryStateAnnotation) {
  FixtureOptions fo;
  fo.target_particles = 100;
  const Fixture fx = write_fixture("io_history", fo);
  const auto h = read_history(fx.dir + "/history.csv");
  ASSERT_TRUE(h.has_value());
  // The ledger's `strain` column is strain energy: never taken for a strain.
  EXPECT_EQ(h->table.header[h->column_containing("strain")], "axial_strain");
  EXPECT_TRUE(is_energy_column("strain"));
  EXPECT_TRUE(is_energy_column("ledger_total"));
  EXPECT_FALSE(is_energy_column("energy_closure")); // a ratio, not J
  EXPECT_FALSE(is_energy_column("axial_strain"));
  const std::string s = state_annotation(*h, fx.times.back());
  EXPECT_NE(s.find("ε = 1 %"), std::string::npos) << s; // final axial strain 0.01
  EXPECT_NE(s.find("MPa"), std::string::npos) << s;
}

TEST(RenderExport, CracksAndWallsReadBackInParaViewFormat) {
  FixtureOptions fo;
  fo.target_particles = 300;
  const Fixture fx = write_fixture("export", fo);
  const auto snaps = read_pvd(fx.dir + "/particles.pvd");
  const std::string out = fx.dir + "/render";
  const ExportResult r = export_run(fx.dir, snaps, out);
  ASSERT_EQ(r.crack_vtp.size(), snaps.size());
  const auto cracks = read_cracks(fx.dir + "/cracks.csv");
  for (std::size_t i = 0; i < snaps.size(); ++i) {
    auto pd = read_vtp(r.crack_vtp[i]);
    std::size_t expected = 0;
    for (const auto& c : cracks)
      expected += c.time <= snaps[i].time ? 1 : 0;
    EXPECT_EQ(static_cast<std::size_t>(pd->GetNumberOfCells()), expected) << r.crack_vtp[i];
    for (const char* name : {"rgb", "mode", "family", "time", "radius"}) {
      auto* a = pd->GetCellData()->GetArray(name);
      ASSERT_NE(a, nullptr) << name;
      EXPECT_EQ(a->GetNumberOfTuples(), pd->GetNumberOfCells()) << name;
    }
  }
  // The series file points at the VTPs with the snapshot times.
  const auto series = read_pvd(r.cracks_pvd);
  ASSERT_EQ(series.size(), snaps.size());
  EXPECT_NEAR(series.back().time, snaps.back().time, 1e-12);
  EXPECT_EQ(std::filesystem::path(series.back().vtu), std::filesystem::path(r.crack_vtp.back()));
  auto walls = read_vtp(r.walls_vtp);
  EXPECT_EQ(walls->GetNumberOfCells(), 2); // two platens
  ASSERT_NE(walls->GetCellData()->GetArray("wall"), nullptr);
}

TEST(RenderIO, RowBeingWrittenIsIgnoredButAShortCompleteRowIsAnError) {
  const std::string dir = scratch_dir("io_partial");
  const std::string header = "time,x,y,z,nx,ny,nz,radius,mode,family,model,particle_a,particle_b\n";
  const std::string row = "0,0,0,0,0,0,1,0.001,tensile,matrix,pb,1,2\n";
  std::ofstream(dir + "/growing.csv") << header << row << "0.1,0,0,0,0,0"; // no newline yet
  EXPECT_EQ(read_cracks(dir + "/growing.csv").size(), 1u);
  std::ofstream(dir + "/short.csv") << header << "0.1,0,0,0,0,0\n" << row;
  const std::string m = message_of([&] { read_cracks(dir + "/short.csv"); });
  EXPECT_NE(m.find("short.csv:2"), std::string::npos) << m;
}
