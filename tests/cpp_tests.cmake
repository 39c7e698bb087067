# filled in by the C++ test suite
