#include "workcell/remote/task_host.hpp"

#include <cctype>

namespace workcell::remote {

SessionTopics session_topics(const std::string& session) {
  // DDS topic names take letters, digits, '_' and '/'.
  std::string name = "workcell/" + session + "/";
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '/') c = '_';
  return {name + "cycle_status", name + "joint_counters", name + "feedback", name + "camera", name + "vision"};
}

}  // namespace workcell::remote
