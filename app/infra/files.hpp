#pragma once
// Whether a path the user named is a file the program can read, in words for a message. The
// filesystem's own errors (a symlink loop, a name too long, no permission) are the user's problem,
// not the program's: they become a reason, never an exception.
#include <filesystem>
#include <string>

namespace sm7::app {

// "" when path is a readable regular file; else why not ("no such file", "a directory", "cannot
// be read: Too many levels of symbolic links", ...).
std::string file_problem(const std::filesystem::path& path);

}  // namespace sm7::app
