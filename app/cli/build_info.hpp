#pragma once
// What this program was built from: the version (project(sm7sim VERSION ...), version.hpp) and the
// source commit, `git rev-parse HEAD` at build time with "-modified" when tracked files differed
// from it, or "unknown" when built outside a git checkout (cmake/build_info.cmake writes it at every
// build, and only a new commit recompiles it). Compiled into the program alone, which hands it to
// provenance.json (set_provenance_source_commit), so a new commit relinks nothing but sm7sim.
namespace sm7::app {
const char* source_commit();
}  // namespace sm7::app
