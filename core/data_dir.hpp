#pragma once
// Where the programs find their data (models/sm7.xml, scenes/): the one home of that lookup, used by
// sim/ (the robot model) and app/ (the default scene), decided at run time by what exists:
//
//   1. $SM7_DATA_DIR, when set and not empty;
//   2. the installed share folder beside the binary that holds this code: <dir>/../share/sm7sim (a
//      program in <prefix>/bin) or <dir>/../../../../share/sm7sim (the Python package's extension in
//      <prefix>/lib/python3/dist-packages/sm7), where <dir> is the folder of the program
//      (/proc/self/exe) or of the shared object this code is linked into;
//   3. a build tree's source tree: the folder named by the file kBuildTreeMarker that the build
//      writes at the top of its build folder, found in <dir> or a folder above it.
//
// So an installed copy (or a moved one) reads only its own share folder, and the programs and tests
// of a build tree need no installation. No path of the source tree is compiled into any binary.
#include <filesystem>
#include <string>

namespace sm7 {

// The file a build folder holds at its top: one line, the source tree's path.
inline constexpr const char* kBuildTreeMarker = "sm7sim-source-dir.txt";

// The data folder (above); throws std::runtime_error naming the places looked in when none exists.
std::string data_dir();

// The folder holding sm7.xml: $SM7_MODELS_DIR when set and not empty, else data_dir() + "/models".
std::string models_dir();

// The folder of the program, or of the shared object, this code is linked into (empty if unknown).
std::filesystem::path binary_dir();

// The lookup of data_dir() for a given $SM7_DATA_DIR value (null: unset) and binary folder.
std::string find_data_dir(const char* env_value, const std::filesystem::path& binary_folder);

}  // namespace sm7
