// A shared library without c3reg's entry point: the loader must say it is not a plugin.
extern "C" __attribute__((visibility("default"))) int some_other_function() { return 7; }
