// What machine a result came from (recorded beside every result and printed by every benchmark).
#pragma once

#include <string>

namespace c3reg {

struct MachineInfo {
  std::string hostname, cpu_model, os;
  int cores = 0;  // logical processors available to this process
};
MachineInfo machine_info();
std::string machine_summary();  // "2 cores, Intel(R) Xeon(R) ..., Debian GNU/Linux 12 (bookworm), host x"
std::string utc_timestamp();    // "2026-12-12T18:00:00Z"

}  // namespace c3reg
