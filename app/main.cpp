// sm7sim: the command-line entry point. Each subcommand lives in app/cmd_*.cpp.
#include <iostream>

int main() {
  std::cerr << "sm7sim: under construction\n";
  return 1;
}
