// Reads the machine's description from /proc and /etc/os-release.
#include "c3reg/machine.h"

#include <sched.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <thread>

namespace c3reg {

MachineInfo machine_info() {
  MachineInfo m;
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) == 0) m.hostname = host;
  cpu_set_t set;
  m.cores = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : static_cast<int>(std::thread::hardware_concurrency());
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      m.cpu_model = line.substr(line.find(':') + 2);
      break;
    }
  std::ifstream os("/etc/os-release");
  while (std::getline(os, line))
    if (line.rfind("PRETTY_NAME=", 0) == 0) {
      m.os = line.substr(12);
      if (m.os.size() >= 2 && m.os.front() == '"') m.os = m.os.substr(1, m.os.size() - 2);
    }
  return m;
}

std::string machine_summary() {
  MachineInfo m = machine_info();
  return std::to_string(m.cores) + " cores, " + (m.cpu_model.empty() ? "unknown CPU" : m.cpu_model) + ", " +
         (m.os.empty() ? "unknown OS" : m.os) + ", host " + m.hostname;
}

std::string utc_timestamp() {
  std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

}  // namespace c3reg
