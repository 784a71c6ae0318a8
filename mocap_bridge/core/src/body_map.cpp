#include "coflow/mocap/body_map.hpp"

#include <string>

namespace coflow::mocap {

RigidBodyMap::RigidBodyMap(std::vector<Entry> entries) : entries_(std::move(entries)) {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    for (std::size_t j = i + 1; j < entries_.size(); ++j) {
      if (entries_[i].body_id == entries_[j].body_id) {
        throw std::invalid_argument("rigid body id " + std::to_string(entries_[i].body_id) +
                                    " is mapped twice");
      }
      if (entries_[i].agent_id == entries_[j].agent_id) {
        throw std::invalid_argument("agent id " + std::to_string(entries_[i].agent_id) +
                                    " is mapped to two rigid bodies");
      }
    }
  }
}

}  // namespace coflow::mocap
