// liboris's own symbol: the package version. Everything else in the library comes from the
// rig, speech and library modules, linked in whole (cmake/package.cmake).

extern "C" const char* oris_package_version() { return ORIS_VERSION; }
