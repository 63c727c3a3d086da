// Bad input, one case per kind of problem and format: the loader throws an Error naming the file and the
// problem, and `spanshade render` prints that on one line of stderr, exits non-zero (not by a signal) and
// leaves no output file behind.
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh.hpp>

#include <sys/stat.h>
#include <sys/wait.h>

#include <dirent.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "mesh_files.hpp"

namespace spanshade::test {
namespace {

struct BadCase {
  const char* file;     // written into a temp dir (unless content is null: the file does not exist)
  std::string content;  // file bytes
  const char* problem;  // expected in the message
};

std::string ply(const std::string& format, const std::string& counts_and_props, const std::string& body) {
  return "ply\nformat " + format + " 1.0\n" + counts_and_props + "end_header\n" + body;
}
const std::string kPlyTri =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\n";

std::string binary_triangle_ply(bool big, float y1, int last_index, std::size_t keep_bytes) {
  Bytes b;
  b.big = big;
  for (float f : {0.0f, 0.0f, 0.0f, 1.0f, y1, 0.0f, 0.0f, 1.0f, 0.0f}) b.f32(f);
  b.u8(3), b.i32(0), b.i32(1), b.i32(last_index);
  return ply(big ? "binary_big_endian" : "binary_little_endian", kPlyTri, b.out.substr(0, keep_bytes));
}

std::vector<BadCase> bad_cases() {
  const float inf = std::numeric_limits<float>::infinity();
  const std::string tri_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::vector<BadCase> cases = {
      {"missing.obj", "", "cannot open: No such file or directory"},
      {"a_directory.obj", "", "it is a directory"},
      {"mesh.xyz", tri_obj + "f 1 2 3\n", "unsupported mesh format '.xyz'"},
      // Empty files, every format.
      {"empty.obj", "", "the file is empty"},
      {"empty.ply", "", "the file is empty"},
      {"empty.off", "", "the file is empty"},
      {"empty.stl", "", "the file is empty"},
      // Malformed.
      {"junk.obj", "this is not\na mesh at all\n", "no mesh data found"},
      {"junk.ply", "garbage\x01\x02", "not a PLY file"},
      {"badtype.ply", ply("ascii", "element vertex 3\nproperty quaternion x\n", "0\n0\n0\n"),
       "unknown property type 'quaternion'"},
      {"badcount.ply", ply("ascii", "element vertex -3\nproperty float x\n", "0\n"), "element 'vertex' has count '-3'"},
      {"junk.off", "NOT A MESH\n1 2 3\n", "not an OFF file"},
      {"nocounts.off", "OFF\nthree one zero\n", "malformed OFF header"},
      {"junk.stl", std::string(100, 'x'), "binary STL header declares"},
      // Truncated.
      {"truncated_le.ply", binary_triangle_ply(false, 0.0f, 2, 30), "truncated file or absurd count"},
      {"truncated_be.ply", binary_triangle_ply(true, 0.0f, 2, 44), "truncated file: the data of 'face' element 0"},
      {"truncated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "truncated file or absurd count"},
      {"truncated.stl", cube_stl_binary().substr(0, 84 + 50 * 5 + 17), "binary STL header declares 12 triangles"},
      {"short.stl", std::string(40, '\0'), "less than its 84-byte header"},
      // NaN and infinity.
      {"nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "NaN or infinite coordinate"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "NaN or infinite coordinate"},
      {"inf_be.ply", binary_triangle_ply(true, inf, 2, 1000), "NaN or infinite coordinate"},
      {"nan.stl", stl_binary({{0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 0}}),
       "NaN or infinite coordinate"},
      // Out-of-range indices.
      {"range.obj", tri_obj + "f 1 2 9\n", "out of range"},
      {"range_negative.obj", tri_obj + "f 1 2 -9\n", "out of range"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", "out of range"},
      {"range.ply", ply("ascii", kPlyTri, "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), "out of range"},
      {"range_le.ply", binary_triangle_ply(false, 0.0f, -5, 1000), "out of range"},
      // Absurd counts in a header (each would otherwise make assimp allocate gigabytes).
      {"absurd.off", "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "absurd count"},
      {"absurd.ply",
       ply("ascii", "element vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n", "0 0 0\n"),
       "absurd count"},
      {"absurd_le.ply",
       ply("binary_little_endian",
           "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 2000000000\nproperty "
           "list uchar int vertex_indices\n",
           std::string(49, '\0')),
       "absurd count"},
      {"absurd.stl", std::string(80, ' ') + std::string("\xff\xff\xff\x7f", 4) + std::string(50, '\0'), "absurd count"},
      // No faces, or only degenerate ones.
      {"nofaces.obj", tri_obj, "has no faces"},
      {"nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"},
      {"nofaces.ply",
       ply("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n",
           "0 0 0\n1 0 0\n0 1 0\n"),
       "no"},
      {"degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n", "all 2 faces are degenerate"},
      {"degenerate.stl", stl_binary({{0, 0, 0, 1, 1, 1, 2, 2, 2}}), "all 1 faces are degenerate"},
  };
  return cases;
}

std::string setup_case(const TempDir& dir, const BadCase& c) {
  const std::string name = c.file;
  if (name == "missing.obj") return dir.file(name);
  if (name == "a_directory.obj") {
    mkdir(dir.file(name).c_str(), 0755);
    return dir.file(name);
  }
  return dir.write(name, c.content);
}

TEST(MeshBad, LoaderNamesFileAndProblem) {
  TempDir dir;
  for (const BadCase& c : bad_cases()) {
    const std::string path = setup_case(dir, c);
    try {
      const raster::Mesh m = raster::load_mesh(path);
      ADD_FAILURE() << c.file << ": accepted (" << m.triangles.size() << " triangles)";
    } catch (const raster::Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << c.file << ": message does not start with the path: " << msg;
      EXPECT_NE(msg.find(c.problem), std::string::npos) << c.file << ": expected '" << c.problem << "' in: " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << c.file << ": not one line: " << msg;
    }
  }
}

// Runs the CLI; returns its exit status (-1 if it died by a signal) and its stderr.
int run_cli(const std::string& args, const std::string& err_file, std::string* err) {
  // SPANSHADE_TEST_LAUNCHER: the emulator a cross build runs its executables under (tests/CMakeLists.txt).
  const char* launcher = std::getenv("SPANSHADE_TEST_LAUNCHER");
  const std::string prefix = launcher != nullptr && *launcher != '\0' ? std::string(launcher) + " " : "";
  const int rc = std::system((prefix + SPANSHADE_CLI + " render " + args + " >/dev/null 2>'" + err_file + "'").c_str());
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  *err = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.push_back(n);
    }
    closedir(d);
  }
  return names;
}

void expect_cli_fails(const std::string& args, const std::string& what, const std::string& problem) {
  TempDir out;
  std::string err;
  const std::string outputs = " -o '" + out.file("image.png") + "' --error-map '" + out.file("err.png") +
                              "' --capture '" + out.file("frame.cap") + "'";
  TempDir logs;
  const int status = run_cli(args + outputs, logs.file("stderr.txt"), &err);
  EXPECT_GT(status, 0) << args << ": exit status " << status << " (want non-zero, and no signal)";
  EXPECT_NE(err.find("spanshade render: "), std::string::npos) << args << ": " << err;
  EXPECT_NE(err.find(what), std::string::npos) << args << ": stderr does not name '" << what << "': " << err;
  EXPECT_NE(err.find(problem), std::string::npos) << args << ": stderr lacks '" << problem << "': " << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": not one line: " << err;
  EXPECT_TRUE(files_in(out.path()).empty()) << args << ": left " << files_in(out.path()).size() << " output file(s)";
}

TEST(MeshBad, CliOneLineErrorNoOutput) {
  TempDir dir;
  for (const BadCase& c : bad_cases()) {
    const std::string path = setup_case(dir, c);
    SCOPED_TRACE(c.file);
    expect_cli_fails("'" + path + "' --size 64x64", path, c.problem);
  }
}

TEST(MeshBad, CliAbsurdImageSize) {
  expect_cli_fails("--size 100000x100000", "image size 100000x100000", "too large");
  expect_cli_fails("--size 16384x16384", "image size 16384x16384", "too large");
  expect_cli_fails("--size 0x64", "image size 0x64", "at least 1");
  expect_cli_fails("--size 99999999999999x2", "--size", "expected WxH");
  expect_cli_fails("--size big", "--size 'big'", "expected WxH");
}

TEST(MeshBad, CliBadOptions) {
  expect_cli_fails("--method fastest", "fastest", "unknown method");
  expect_cli_fails("--isa mmx", "mmx", "unknown ISA");
  expect_cli_fails("--view 9", "--view '9'", "expected 0..3");
  expect_cli_fails("--material chrome", "chrome", "expected diffuse or specular");
  expect_cli_fails("--tolerance -1 --method adaptive", "tolerance", "");
  expect_cli_fails("procedural:cube-100", "cube-100", "unknown procedural mesh");
}

// --light and --viewer (tools/cli/scene_options.cpp): each malformed value is a one-line error naming it.
TEST(MeshBad, CliBadLightsAndViewer) {
  const std::string usage = "expected dir:X,Y,Z, point:X,Y,Z or spot:X,Y,Z:DX,DY,DZ:CUTOFF_DEG:EXPONENT";
  expect_cli_fails("--light lamp:0,1,0", "--light 'lamp:0,1,0'", usage);
  expect_cli_fails("--light point:1,2", "--light 'point:1,2'", usage);
  expect_cli_fails("--light point:1,2,3,4", "--light 'point:1,2,3,4'", usage);
  expect_cli_fails("--light point:1,2,x", "--light 'point:1,2,x'", usage);
  expect_cli_fails("--light point:1,2,nan", "--light 'point:1,2,nan'", usage);
  expect_cli_fails("--light point:1,2,1e39", "--light 'point:1,2,1e39'", usage);
  expect_cli_fails("--light point:0,1,0:0,-1,0", "--light 'point:0,1,0:0,-1,0'", usage);
  expect_cli_fails("--light dir:0,0,0", "--light 'dir:0,0,0'", "the direction is zero");
  expect_cli_fails("--light spot:0,1,0:0,-1,0:30", "--light 'spot:0,1,0:0,-1,0:30'", usage);
  expect_cli_fails("--light spot:0,1,0:0,0,0:30:2", "--light 'spot:0,1,0:0,0,0:30:2'", "the spot axis is zero");
  expect_cli_fails("--light spot:0,1,0:0,-1,0:95:2", "--light 'spot:0,1,0:0,-1,0:95:2'",
                   "CUTOFF_DEG must be in [0, 90] or 180");
  expect_cli_fails("--light spot:0,1,0:0,-1,0:-1:2", "--light 'spot:0,1,0:0,-1,0:-1:2'", "CUTOFF_DEG");
  expect_cli_fails("--light spot:0,1,0:0,-1,0:30:5000", "--light 'spot:0,1,0:0,-1,0:30:5000'",
                   "EXPONENT must be in [0, 4096]");
  expect_cli_fails("--light spot:0,1,0:0,-1,0:30:-1", "--light 'spot:0,1,0:0,-1,0:30:-1'", "EXPONENT");
  expect_cli_fails("--light dir:0,0,1 --light dir:0,0,1 --light dir:0,0,1 --light dir:0,0,1 --light point:0,2,0",
                   "--light given 5 times", "at most 4");
  expect_cli_fails("--viewer far", "--viewer 'far'", "expected infinite or local");
  expect_cli_fails("--viewer ''", "--viewer ''", "expected infinite or local");
  // A method that does not shade positional scenes is refused by prepare(), with the methods that do.
  expect_cli_fails("--method lyon --light point:0,2,0", "cannot prepare the shader", "exact");
}

TEST(MeshBad, CliUnwritableOutputLeavesNothing) {
  TempDir out;
  std::string err;
  const int status =
      run_cli("--size 32x32 -o '" + out.file("image.png") + "' --error-map '" + out.file("no/such/dir/err.png") + "'",
              out.file("../spanshade-stderr.txt"), &err);
  EXPECT_GT(status, 0);
  EXPECT_NE(err.find("no/such/dir/err.png"), std::string::npos) << err;
  EXPECT_TRUE(files_in(out.path()).empty()) << "left " << files_in(out.path()).size() << " file(s)";
  std::remove(out.file("../spanshade-stderr.txt").c_str());
}

}  // namespace
}  // namespace spanshade::test
