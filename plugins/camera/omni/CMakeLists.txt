# The omnidirectional (Scaramuzza) camera plugin: algorithm library c3reg_omni_algo and module libc3reg_omni.so.
c3reg_add_plugin(NAME omni ALGORITHM omni_camera.cpp ADAPTER plugin.cpp)
