# Depth estimator `files`: target depth frames read from a folder.
c3reg_add_plugin(NAME files ALGORITHM files_depth.cpp ADAPTER plugin.cpp)
