// The case reader: every user error is one line naming the file and the JSON path; a channel or box with depth_m
// is a 3D scene, and what the engine cannot run in 3D yet is refused by the reader.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "hemo/io/case_reader.hpp"
#include "hemo/io/output_files.hpp"

using hemo::io::CaseError;
using hemo::io::read_case;
using nlohmann::json;

namespace {
json minimal() {
  return json::parse(R"({
    "name": "t",
    "geometry": {"type": "channel", "length_m": 1e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "fluid": {"density_kg_m3": 1060, "viscosity": {"model": "newtonian", "mu_Pa_s": 0.0035}},
    "lbm": {"tau": 0.8},
    "run": {"steps": 10}
  })");
}
// A channel with depth_m: a 3D case (the reader's part of 3D; the engine comes with the 3D issue).
json channel_3d() {
  json j = minimal();
  j["geometry"]["depth_m"] = 6e-4;
  j["body_force"] = {{"acceleration_m_s2", {0.1, 0, 0}}};
  return j;
}
std::string error_of(const json& j) {
  try {
    read_case(j, "case.json");
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("A minimal case is read with every default filled in", "[unit][io]") {
  const auto sc = read_case(minimal(), "case.json");
  CHECK(sc.lbm.collision == hemo::lbm::CollisionKind::TRT);
  CHECK(sc.lbm.Lambda == Approx(3.0 / 16.0));
  CHECK(sc.faces[0].type == hemo::FaceSpec::Type::Periodic);
  CHECK(sc.faces[2].type == hemo::FaceSpec::Type::Wall);
  CHECK(sc.output.directory == "out/t");
  CHECK(sc.resolved["run"]["output_interval_steps"] == 0);
  CHECK(sc.resolved["boundaries"]["top"]["type"] == "wall");
}

TEST_CASE("Case errors name the file, the JSON path and the problem", "[unit][io]") {
  auto j = minimal();
  j["lbm"]["tua"] = 0.8;
  CHECK(error_of(j) == "case.json: /lbm/tua: unknown key (did you mean \"tau\"?)");

  j = minimal();
  j["fluid"]["density_kg_m3"] = "heavy";
  CHECK(error_of(j) == "case.json: /fluid/density_kg_m3: must be a number (got string)");

  j = minimal();
  j["fluid"]["density_kg_m3"] = -1;
  CHECK(error_of(j) == "case.json: /fluid/density_kg_m3: must be > 0 (got -1)");

  j = minimal();
  j["fluid"]["viscosity"]["mu_Pa_s"] = 0;
  CHECK(error_of(j) == "case.json: /fluid/viscosity/mu_Pa_s: must be > 0 (got 0)");

  j = minimal();
  j["geometry"]["dx_m"] = 0;
  CHECK(error_of(j) == "case.json: /geometry/dx_m: must be > 0 (got 0)");

  j = minimal();
  j["lbm"]["tau"] = 0.5;
  CHECK(error_of(j).rfind("case.json: /lbm/tau: must be > 0.5", 0) == 0);

  j = minimal();
  j.erase("run");
  CHECK(error_of(j) == "case.json: /run: required key is missing");

  j = minimal();
  j["lbm"]["collision"] = "lbgk";
  CHECK(error_of(j) == "case.json: /lbm/collision: unknown value \"lbgk\" (expected one of: bgk, trt, regularized, mrt)");

  j = minimal();
  j["boundaries"] = {{"left", {{"type", "periodic"}}}, {"right", {{"type", "wall"}}}};
  CHECK(error_of(j) == "case.json: /boundaries/right: periodic faces must come in pairs");

  j = minimal();
  j["geometry"]["length_m"] = 1.05e-3;
  CHECK(error_of(j).rfind("case.json: /geometry/length_m: must be a whole multiple of dx_m", 0) == 0);

  j = minimal();
  j["lbm"]["dt_s"] = 1e-5;
  CHECK(error_of(j) == "case.json: /lbm/dt_s: give exactly one of tau, dt_s and mach_target");
}

TEST_CASE("A malformed or missing case file is one clear line", "[unit][io]") {
  CHECK_THROWS_WITH(hemo::io::read_case_file("/nonexistent/case.json"),
                    "/nonexistent/case.json: cannot open the case file");
}

namespace {
namespace fs = std::filesystem;

// A scratch directory of this test process, removed at the end of the scope.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("hemo_unit_io_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

json with_inlet_outlet() {
  auto j = minimal();
  j["boundaries"] = {{"left", {{"type", "velocity_inlet"}, {"mean_velocity_m_s", 0.01}}},
                     {"right", {{"type", "pressure_outlet"}}}};
  return j;
}
json stenosis() {
  auto j = with_inlet_outlet();
  j["geometry"] = {{"type", "stenosis"}, {"length_m", 4e-3}, {"height_m", 1e-3}, {"dx_m", 1e-4},
                   {"lumen_diameter_m", 8e-4}, {"severity_percent", 50}, {"sigma_m", 3e-4}};
  return j;
}
}  // namespace

TEST_CASE("A stenosis that closes on the grid or sits outside the domain is refused", "[unit][io]") {
  CHECK(error_of(stenosis()).empty());
  auto j = stenosis();
  j["geometry"]["severity_percent"] = 100;
  CHECK(error_of(j) == "case.json: /geometry/severity_percent: must be in [0, 100) (100 closes the lumen)");
  j["geometry"]["severity_percent"] = 95;  // throat 0.04 mm < dx 0.1 mm
  CHECK(error_of(j).rfind("case.json: /geometry/severity_percent: leaves a throat of 4e-05 m, less than one cell", 0) == 0);
  j["geometry"]["severity_percent"] = 87;  // throat 0.104 mm: one cell, allowed here (the mask check decides)
  CHECK(error_of(j).empty());
  j = stenosis();
  j["geometry"]["centre_x_m"] = 0.02;
  CHECK(error_of(j) == "case.json: /geometry/centre_x_m: must lie in [0, length_m] (got 0.02, length_m = 0.004)");
  j["geometry"]["centre_x_m"] = 0.0;  // a stenosis centred on the inlet is a valid (half) narrowing
  CHECK(error_of(j).empty());
}

TEST_CASE("Boundaries that trap the inflow or leave a face unpaired name the face", "[unit][io]") {
  CHECK(error_of(with_inlet_outlet()).empty());
  auto j = with_inlet_outlet();
  j["boundaries"]["right"] = {{"type", "wall"}};
  CHECK(error_of(j) == "case.json: /boundaries/right: a wall opposite the velocity inlet on left leaves the inflow "
                       "no way out: make right a pressure_outlet or windkessel");
  j["boundaries"]["right"] = {{"type", "moving_wall"}, {"velocity_m_s", {0, 0.01}}};
  CHECK(error_of(j).rfind("case.json: /boundaries/right: a moving_wall opposite the velocity inlet on left", 0) == 0);
  j["boundaries"]["right"] = {{"type", "velocity_inlet"}, {"mean_velocity_m_s", -0.01}};  // prescribed outflow
  CHECK(error_of(j).empty());
  j["boundaries"].erase("right");
  CHECK(error_of(j) == "case.json: /boundaries/right: missing: a face left out is periodic, which does not pair "
                       "with left (velocity_inlet): periodic faces come in pairs; give right a type");
  j = minimal();
  j["boundaries"] = {{"top", {{"type", "periodic"}}}};
  CHECK(error_of(j) == "case.json: /boundaries/bottom: missing: a face left out is wall, which does not pair with "
                       "top (periodic): periodic faces come in pairs; give bottom a type");
}

TEST_CASE("Windkessel parameters out of range name the key, in a list of outlets too", "[unit][io]") {
  auto j = with_inlet_outlet();
  auto rcr = [&](double Rp, double C, double Rd) {
    j["boundaries"]["right"] = {{"type", "windkessel"}, {"R_p_Pa_s_m3", Rp}, {"C_m3_Pa", C}, {"R_d_Pa_s_m3", Rd}};
    return error_of(j);
  };
  CHECK(rcr(1e8, 1e-10, 1e9).empty());
  CHECK(rcr(-1e8, 1e-10, 1e9) == "case.json: /boundaries/right/R_p_Pa_s_m3: must be >= 0 (got -1e+08)");
  CHECK(rcr(1e8, 1e-10, -1e9) == "case.json: /boundaries/right/R_d_Pa_s_m3: must be >= 0 (got -1e+09)");
  CHECK(rcr(1e8, 0, 1e9) == "case.json: /boundaries/right/C_m3_Pa: must be > 0 (got 0)");
  CHECK(rcr(1e8, -1e-10, 1e9) == "case.json: /boundaries/right/C_m3_Pa: must be > 0 (got -1e-10)");
  j["boundaries"]["right"] = {{"type", "windkessel"},
                              {"outlets", {{{"model", "rc"}, {"C_m3_Pa", 1e-10}, {"R_Pa_s_m3", -1e9}}}}};
  CHECK(error_of(j) == "case.json: /boundaries/right/outlets/0/R_Pa_s_m3: must be >= 0 (got -1e+09)");
  j["boundaries"]["right"] = {{"type", "windkessel"}, {"P_d_Pa", 2000},
                              {"calibrate", {{"mean_pressure_mmHg", 5}, {"pulse_pressure_mmHg", 2}}}};
  CHECK(error_of(j) == "case.json: /boundaries/right/calibrate/mean_pressure_mmHg: must be above P_d_Pa = 2000 Pa "
                       "(15.0012 mmHg)");
  j["boundaries"]["right"]["calibrate"]["mean_pressure_mmHg"] = 90;
  CHECK(error_of(j).empty());
}

TEST_CASE("A boundary velocity above the Mach limit is refused before the run", "[unit][io]") {
  auto j = with_inlet_outlet();
  // tau 0.8, dx 1e-4, nu 3.3e-6: dt = 0.1 dx^2 / nu = 3.03e-4 s; Ma = 1.5 u dt sqrt(3) / dx.
  j["boundaries"]["left"]["mean_velocity_m_s"] = 50.0;
  CHECK(error_of(j).rfind("case.json: /lbm/tau: gives a lattice Mach number of 393.4", 0) == 0);
  j["boundaries"]["left"]["mean_velocity_m_s"] = 0.05;  // Ma 0.39
  CHECK(error_of(j).rfind("case.json: /lbm/tau: gives a lattice Mach number of 0.39", 0) == 0);
  j["run"]["mach_limit"] = 0.5;  // the case's own limit is the one compared
  CHECK(error_of(j).empty());
  j = with_inlet_outlet();
  j["lbm"] = {{"dt_s", 1e-4}};
  j["boundaries"]["left"]["mean_velocity_m_s"] = 1.0;
  CHECK(error_of(j) == "case.json: /lbm/dt_s: gives a lattice Mach number of 2.59808 at the peak boundary velocity "
                       "1.5 m/s, above /run/mach_limit = 0.3 (the run would diverge): lower dt_s");
}

TEST_CASE("Fluid: a preset with a model, and an unknown preset", "[unit][io]") {
  auto j = minimal();
  j["fluid"]["viscosity"] = {{"preset", "carreau_yasuda_boyd_2007"}, {"model", "carreau_yasuda"}};
  CHECK(error_of(j) == "case.json: /fluid/viscosity/model: give either preset or model, not both (a preset sets the model)");
  j["fluid"]["viscosity"] = {{"preset", "carreau_blood"}};
  CHECK(error_of(j).rfind("case.json: /fluid/viscosity/preset: unknown value \"carreau_blood\" (expected one of: ", 0) == 0);
}

TEST_CASE("Files a case names are checked when it is read, relative to the case file", "[unit][io]") {
  const Scratch s;
  const std::string case_file = (s.dir / "case.json").string();
  auto image = with_inlet_outlet();
  image["geometry"] = {{"type", "image"}, {"file", "mask.png"}, {"dx_m", 1e-4}};
  image["boundaries"]["bottom"] = {{"type", "wall"}};
  image["boundaries"]["top"] = {{"type", "wall"}};
  CHECK_THROWS_WITH(read_case(image, case_file),
                    case_file + ": /geometry/file: no such file '" + (s.dir / "mask.png").string() +
                        "' (a relative path is taken from the case file's directory)");
  fs::create_directory(s.dir / "mask.png");
  CHECK_THROWS_WITH(read_case(image, case_file),
                    case_file + ": /geometry/file: '" + (s.dir / "mask.png").string() + "' is not a regular file");
  fs::remove(s.dir / "mask.png");
  s.write("mask.png", "not decoded by the reader");  // decoding is the geometry builder's check
  CHECK(read_case(image, case_file).geometry.image_file == (s.dir / "mask.png").string());

  auto table = with_inlet_outlet();
  table["boundaries"]["left"] = {{"type", "velocity_inlet"}, {"waveform", {{"type", "table"}, {"file", "q.csv"}}}};
  CHECK_THROWS_WITH(read_case(table, case_file), Catch::Contains(": /boundaries/left/waveform/file: no such file '"));
  s.write("q.csv", "time_s, u\n0, 0.1\n0.5, 0.2\n0.4, 0.1\n");
  CHECK_THROWS_WITH(read_case(table, case_file),
                    case_file + ": /boundaries/left/waveform/file: inflow table '" + (s.dir / "q.csv").string() +
                        "' line 4: time_s = 0.4 is not greater than the previous time 0.5 (times must be strictly "
                        "increasing)");
  s.write("q.csv", "time_s, u\n0, 0.01\n0.5, 0.02\n1.0, 0.01\n");
  CHECK(read_case(table, case_file).faces[0].period_s == Approx(1.0));
}

TEST_CASE("A directory given as the case file is named as such", "[unit][io]") {
  const Scratch s;
  CHECK_THROWS_WITH(hemo::io::read_case_file(s.dir.string()), s.dir.string() + ": is a directory, not a case file");
}

TEST_CASE("The output directory check fails with one line and leaves nothing behind", "[unit][io]") {
  using hemo::io::check_output_directory;
  const Scratch s;
  const fs::path deep = s.dir / "a" / "b" / "c";
  CHECK_NOTHROW(check_output_directory(deep.string(), false));
  CHECK_FALSE(fs::exists(s.dir / "a"));
  CHECK_NOTHROW(check_output_directory(deep.string() + "/", false));
  CHECK_FALSE(fs::exists(s.dir / "a"));

  const fs::path file = s.write("plain", "a regular file");
  CHECK_THROWS_WITH(check_output_directory((file / "out").string(), false),
                    (file / "out").string() + ": cannot create the output directory: '" + file.string() +
                        "' is not a directory");
  CHECK_THROWS_WITH(check_output_directory(file.string(), false),
                    file.string() + ": output path exists and is not a directory");
  CHECK_THROWS_WITH(check_output_directory("/proc/hemo-unit-io/out", false),
                    Catch::StartsWith("/proc/hemo-unit-io/out: cannot create the output directory in '/proc' ("));

  const fs::path done = s.dir / "done";
  fs::create_directory(done);
  CHECK_NOTHROW(check_output_directory(done.string(), false));
  s.write("done/summary.json", "{}");
  CHECK_THROWS_WITH(check_output_directory(done.string(), false),
                    done.string() + ": output directory already holds results (use --force to overwrite)");
  CHECK_NOTHROW(check_output_directory(done.string(), true));
  CHECK(fs::exists(done / "summary.json"));
  CHECK_FALSE(fs::exists(done / ".hemo-write-test"));
  CHECK_THROWS_WITH(check_output_directory("", false), "output directory: the path is empty (set /output/directory or --out)");
}

// docs/outputs.md: a run replaces an earlier run's files of the names it writes, and nothing else; a restart into
// its checkpoint's directory keeps the checkpoint and the pictures of the steps before it.
TEST_CASE("A run removes an earlier run's outputs, its pictures of later steps and nothing else", "[unit][io]") {
  using hemo::io::remove_previous_outputs;
  const Scratch s;
  const std::vector<std::string> outputs{"summary.json", "case.resolved.json", "fields.h5", "fields.xdmf",
                                         "timeseries.csv", "timeseries.png", "fields.h5.part", "summary.json.part"};
  const std::vector<std::string> pictures{"png/velocity_100.png", "png/pressure_200.png", "png/wss_300.png",
                                          "png/viscosity_final.png", "png/velocity_400.png.part"};
  const std::vector<std::string> foreign{"notes.txt", "png/velocity_sketch.png", "png/my_final.png", "fields.h5.bak"};
  const auto fill = [&] {
    for (const auto& group : {outputs, pictures, foreign})
      for (const auto& f : group) s.write("run/" + f, "x");
    s.write("run/checkpoint.h5", "x");
  };
  const fs::path run = s.dir / "run";
  fs::create_directories(run / "png");

  fill();
  remove_previous_outputs(run.string(), -1, false);
  for (const auto& f : outputs) CHECK_FALSE(fs::exists(run / f));
  for (const auto& f : pictures) CHECK_FALSE(fs::exists(run / f));
  for (const auto& f : foreign) CHECK(fs::exists(run / f));
  CHECK(fs::exists(run / "checkpoint.h5"));  // only a --force rerun replaces it

  fill();
  remove_previous_outputs(run.string(), 200, false);  // a restart from its checkpoint at step 200
  CHECK(fs::exists(run / "png/velocity_100.png"));
  CHECK(fs::exists(run / "png/pressure_200.png"));
  CHECK_FALSE(fs::exists(run / "png/wss_300.png"));
  CHECK_FALSE(fs::exists(run / "png/viscosity_final.png"));
  CHECK_FALSE(fs::exists(run / "png/velocity_400.png.part"));

  remove_previous_outputs(run.string(), -1, true);
  CHECK_FALSE(fs::exists(run / "checkpoint.h5"));
  for (const auto& f : foreign) CHECK(fs::exists(run / f));
}

TEST_CASE("3D: a channel with depth_m has six faces and three-component vectors", "[unit][io]") {
  const auto sc = read_case(channel_3d(), "case.json");
  CHECK(sc.dimension == 3);
  CHECK(sc.geometry.depth_m == 6e-4);
  REQUIRE(sc.faces.size() == 6);
  CHECK(sc.faces[int(hemo::Face::Back)].type == hemo::FaceSpec::Type::Periodic);
  CHECK(sc.faces[int(hemo::Face::Front)].type == hemo::FaceSpec::Type::Periodic);
  CHECK(sc.faces[int(hemo::Face::Bottom)].type == hemo::FaceSpec::Type::Wall);
  CHECK(sc.body_acceleration_m_s2 == std::vector<double>{0.1, 0, 0});
  for (const auto& f : sc.faces) CHECK(f.wall_velocity_m_s.size() == 3);
  CHECK(sc.resolved["boundaries"]["front"]["type"] == "periodic");
  CHECK(sc.resolved["geometry"]["depth_m"] == 6e-4);

  auto box = channel_3d();
  box["geometry"]["type"] = "box";
  box["boundaries"] = {{"top", {{"type", "moving_wall"}, {"velocity_m_s", {0.001, 0, 0.001}}}}};
  const auto b = read_case(box, "case.json");
  CHECK(b.faces[int(hemo::Face::Back)].type == hemo::FaceSpec::Type::Wall);
  CHECK(b.faces[int(hemo::Face::Left)].type == hemo::FaceSpec::Type::Wall);
  CHECK(b.faces[int(hemo::Face::Top)].wall_velocity_m_s == std::vector<double>{0.001, 0, 0.001});
}

TEST_CASE("3D: what the engine cannot run yet is refused in one line naming the key", "[unit][io]") {
  auto j = channel_3d();
  j["body_force"]["acceleration_m_s2"] = {0.1, 0};
  CHECK(error_of(j) == "case.json: /body_force/acceleration_m_s2: must be an array of three numbers [x, y, z]");

  j = channel_3d();
  j["boundaries"] = {{"left", {{"type", "velocity_inlet"}, {"mean_velocity_m_s", 0.01}}},
                     {"right", {{"type", "pressure_outlet"}}}};
  CHECK(error_of(j) == "case.json: /boundaries/left/type: velocity_inlet: 3D supports periodic and wall faces only "
                       "(openings come with the 3D issue)");

  j = channel_3d();
  j["sph"] = json::object();
  CHECK(error_of(j).rfind("case.json: /sph: not in 3D yet", 0) == 0);

  j = channel_3d();
  j["validation"] = {{"reference", "couette"}};
  CHECK(error_of(j).rfind("case.json: /validation/reference: couette: a 3D case compares with none or poiseuille",
                          0) == 0);
  j["validation"] = {{"reference", "poiseuille"}};
  CHECK(error_of(j).empty());

  j = channel_3d();
  j["geometry"]["depth_m"] = 6.5e-4;
  CHECK(error_of(j).rfind("case.json: /geometry/depth_m: must be a whole multiple of dx_m", 0) == 0);

  j = json::parse(R"({"name": "t", "fluid": {"viscosity": {"mu_Pa_s": 0.0035}}, "lbm": {"tau": 0.8},
    "geometry": {"type": "cylinder", "dx_m": 0.01, "depth_m": 0.1}, "run": {"steps": 1}})");
  CHECK(error_of(j) == "case.json: /geometry/depth_m: only a channel or box can be 3D (type cylinder is 2D)");
}

TEST_CASE("2D: a case gains no key, and back and front are faces of a 3D case only", "[unit][io]") {
  auto j = channel_3d();
  j["geometry"].erase("depth_m");
  j["body_force"]["acceleration_m_s2"] = {0.1, 0};
  const auto sc = read_case(j, "case.json");
  CHECK(sc.dimension == 2);
  CHECK(sc.faces.size() == 4);
  CHECK_FALSE(sc.resolved["geometry"].contains("depth_m"));
  CHECK(sc.resolved["boundaries"].size() == 4);
  j["boundaries"] = {{"back", {{"type", "wall"}}}};
  CHECK(error_of(j) == "case.json: /boundaries/back: a face of a 3D case only (a channel or box with "
                       "/geometry/depth_m)");
}
