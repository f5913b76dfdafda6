// The project's version string, one place.
namespace sm7::app {
const char* version() {
  return "0.1.0";
}
}  // namespace sm7::app
