#include "aerobat/apps/wiring.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "aerobat/apps/text_escape.hpp"

namespace aerobat::apps {

void Wiring::task(const middleware::TaskConfig& config) {
  for (const auto& t : tasks_) {
    if (t.config.name == config.name) throw std::logic_error("wiring: task '" + config.name + "' declared twice");
  }
  tasks_.push_back({config, {}, {}});
}

Wiring::TaskInfo& Wiring::taskInfo(std::string_view task) {
  for (auto& t : tasks_) {
    if (t.config.name == task) return t;
  }
  throw std::logic_error("wiring: task '" + std::string(task) + "' connected before it was declared");
}

void Wiring::connect(ChannelId id, const char* kind, std::size_t capacity, std::string_view task, bool produces) {
  TaskInfo& holder = taskInfo(task);
  auto it = std::find_if(channels_.begin(), channels_.end(), [&](const ChannelInfo& c) { return c.name == id.name; });
  if (it == channels_.end()) {
    channels_.push_back({id.name, id.type, kind, capacity, {}, {}});
    it = channels_.end() - 1;
  }
  ChannelInfo& c = *it;
  const std::string who(task);
  if (produces) {
    if (!c.producer.empty()) {
      throw std::logic_error("wiring: channel '" + c.name + "' has two producers (" + c.producer + ", " + who + ")");
    }
    c.producer = who;
  } else {
    if (!c.consumers.empty()) {
      throw std::logic_error("wiring: channel '" + c.name + "' has two consumers (" + c.consumers.front() + ", " +
                             who + "): queues and mailboxes are single-reader");
    }
    c.consumers.push_back(who);
  }
  (produces ? holder.out : holder.in).push_back(c.name);
}

std::string Wiring::text() const {
  std::ostringstream os;
  for (const auto& t : tasks_) {
    os << "task " << t.config.name << " rate_hz=" << t.config.rateHz() << " deadline_ms=" << t.config.deadlineMs()
       << " priority=" << t.config.priority << " cpu=" << t.config.cpu << " in=[" << joined(t.in, ",") << "] out=["
       << joined(t.out, ",") << "]\n";
  }
  for (const auto& c : channels_) {
    os << "channel " << c.name << " " << c.type << " " << c.kind;
    if (c.capacity > 0) os << "[" << c.capacity << "]";
    os << " " << (c.producer.empty() ? "-" : c.producer) << " -> "
       << (c.consumers.empty() ? "-" : joined(c.consumers, ",")) << "\n";
  }
  return os.str();
}

std::string Wiring::mermaid() const {
  std::ostringstream os;
  os << "flowchart LR\n";
  for (const auto& t : tasks_) {
    os << "  " << t.config.name << "[\"" << t.config.name << "<br/>" << t.config.rateHz() << " Hz, "
       << t.config.deadlineMs() << " ms\"]\n";
  }
  for (const auto& c : channels_) {
    if (c.producer.empty() || c.consumers.empty()) continue;
    for (const auto& consumer : c.consumers) {
      // Queues (streams that must not drop) as solid arrows, mailboxes (latest value) dotted.
      os << "  " << c.producer << (c.kind == "queue" ? " -->|\"" : " -.->|\"") << c.name << ": " << c.type
         << "\"| " << consumer << "\n";
    }
  }
  return os.str();
}

}  // namespace aerobat::apps
