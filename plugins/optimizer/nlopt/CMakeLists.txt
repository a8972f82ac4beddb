# NLopt's derivative-free algorithms as the `nlopt` optimizer: algorithm library c3reg_nlopt_algo and module
# libc3reg_nlopt.so.
find_package(NLopt REQUIRED)
c3reg_add_plugin(NAME nlopt ALGORITHM nlopt_optimizer.cpp ADAPTER plugin.cpp LIBS NLopt::nlopt)
