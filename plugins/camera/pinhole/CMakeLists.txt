# The pinhole camera plugin: algorithm library c3reg_pinhole_algo and module libc3reg_pinhole.so.
c3reg_add_plugin(NAME pinhole ALGORITHM pinhole_camera.cpp ADAPTER plugin.cpp)
