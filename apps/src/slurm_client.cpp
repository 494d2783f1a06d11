#include "aerobat/apps/slurm_client.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>
#include <stdexcept>

#include "aerobat/apps/text_escape.hpp"

extern char** environ;

namespace aerobat::apps {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream is(s);
  while (std::getline(is, part, sep)) parts.push_back(part);
  return parts;
}

/// A command's words for an error message.
std::string commandText(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + shellWord(a);
  return s;
}

/// The first line of a tool's complaint, for one-line errors.
std::string firstLine(const ToolResult& r) {
  const std::string text = trim(r.err.empty() ? r.out : r.err);
  const std::string line = text.substr(0, text.find('\n'));
  return line.empty() ? "exit code " + std::to_string(r.exit_code) : line;
}

/// The final states: a job in one of them never runs again.
const std::set<std::string, std::less<>> kFinalStates = {
    "BOOT_FAIL", "CANCELLED", "COMPLETED", "DEADLINE", "FAILED", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED",
    "REVOKED",   "TIMEOUT"};
const std::set<std::string, std::less<>> kPendingStates = {"PENDING", "REQUEUED", "REQUEUE_FED", "REQUEUE_HOLD",
                                                           "RESV_DEL_HOLD", "SPECIAL_EXIT"};

}  // namespace

ToolResult runTool(const std::vector<std::string>& argv) {
  ToolResult r;
  std::array<int, 2> out_pipe{-1, -1}, err_pipe{-1, -1};
  if (pipe2(out_pipe.data(), O_CLOEXEC) != 0 || pipe2(err_pipe.data(), O_CLOEXEC) != 0) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) {
      if (fd >= 0) close(fd);
    }
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  // Its own process group: a Ctrl-C at the terminal is the campaign's to handle (it then
  // runs scancel), not a reason for a squeue in flight to die.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv.at(0).c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    r.err = "cannot run " + argv[0] + ": " + std::strerror(rc);
    return r;
  }
  std::array<pollfd, 2> fds{pollfd{out_pipe[0], POLLIN, 0}, pollfd{err_pipe[0], POLLIN, 0}};
  std::array<std::string*, 2> sinks{&r.out, &r.err};
  int open_fds = 2;
  while (open_fds > 0) {
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buf[4096];
      const ssize_t n = read(fds[i].fd, buf, sizeof(buf));
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (const auto& f : fds) {
    if (f.fd >= 0) close(f.fd);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return r;
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

SlurmConfig parseSlurmConfig(const std::string& text) {
  SlurmConfig c;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    try {
      if (key == "MaxArraySize") c.max_array_size = std::stol(value);
      if (key == "KillWait") c.kill_wait_s = std::stol(value);  // "30 sec"
    } catch (const std::exception&) {
      throw std::runtime_error("scontrol show config: unreadable " + key + " '" + value + "'");
    }
    if (key == "AccountingStorageType") c.accounting = !value.empty() && value != "accounting_storage/none";
  }
  return c;
}

SlurmTaskStates parseSqueue(const std::string& text) {
  SlurmTaskStates states;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    const auto f = splitOn(trim(line), '|');
    if (f.size() < 3 || f[1].empty() || !std::isdigit(static_cast<unsigned char>(f[1][0]))) continue;
    states[f[0] + "_" + f[1]] = f[2];
  }
  return states;
}

SlurmTaskStates parseSacct(const std::string& text) {
  SlurmTaskStates states;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    const auto f = splitOn(trim(line), '|');
    if (f.size() < 2) continue;
    const auto us = f[0].find('_');
    if (us == std::string::npos || f[0].find('[') != std::string::npos) continue;
    states[f[0]] = f[1].substr(0, f[1].find(' '));
  }
  return states;
}

bool isFinalSlurmState(const std::string& state) { return kFinalStates.count(state) != 0; }
bool isPendingSlurmState(const std::string& state) { return kPendingStates.count(state) != 0; }

SlurmConfig SlurmClient::config() const {
  const std::vector<std::string> argv = {"scontrol", "show", "config"};
  const ToolResult r = runTool(argv);
  if (r.exit_code != 0) throw std::runtime_error("`scontrol show config` failed: " + firstLine(r));
  return parseSlurmConfig(r.out);
}

std::string SlurmClient::submit(const SlurmArraySubmit& s) const {
  std::string array = "--array=0-" + std::to_string(s.tasks - 1);
  if (s.max_running > 0) array += "%" + std::to_string(s.max_running);
  std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=" + s.job_name, array,
                                   "--output=" + s.output_pattern, "--chdir=" + s.chdir};
  if (!s.partition.empty()) argv.push_back("--partition=" + s.partition);
  if (!s.time_limit.empty()) argv.push_back("--time=" + s.time_limit);
  argv.insert(argv.end(), s.extra.begin(), s.extra.end());
  argv.insert(argv.end(), s.script_and_args.begin(), s.script_and_args.end());
  const ToolResult r = runTool(argv);
  const std::string id = trim(r.out).substr(0, trim(r.out).find(';'));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error(commandText(argv) + " failed: " + firstLine(r));
  }
  return id;
}

std::optional<SlurmTaskStates> SlurmClient::queue(const std::vector<std::string>& array_ids) const {
  if (array_ids.empty()) return SlurmTaskStates{};
  const ToolResult r = runTool({"squeue", "-h", "-r", "--states=all", "-o", "%F|%K|%T", "-j", joined(array_ids, ",")});
  if (r.exit_code == 0) return parseSqueue(r.out);
  // Every job already left the controller (past MinJobAge): none is queued.
  if (r.err.find("Invalid job id") != std::string::npos) return SlurmTaskStates{};
  return std::nullopt;
}

SlurmTaskStates SlurmClient::accounting(const std::vector<std::string>& array_ids) const {
  if (array_ids.empty()) return {};
  const ToolResult r = runTool({"sacct", "-n", "-P", "-X", "-o", "JobID,State", "-j", joined(array_ids, ",")});
  return r.exit_code == 0 ? parseSacct(r.out) : SlurmTaskStates{};
}

bool SlurmClient::cancel(const std::vector<std::string>& array_ids, std::string& why) const {
  if (array_ids.empty()) return true;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), array_ids.begin(), array_ids.end());
  const ToolResult r = runTool(argv);
  if (r.exit_code == 0) return true;
  why = firstLine(r);
  return false;
}

std::string shellWord(const std::string& arg) {
  if (arg.empty()) return "''";
  const bool plain = std::all_of(arg.begin(), arg.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return std::isalnum(c) || (ch != '\0' && std::strchr("_@%+=:,./-", ch) != nullptr);
  });
  if (plain) return arg;
  std::string w = "$'";
  for (const char ch : arg) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '\\' || ch == '\'') {
      w += '\\';
      w += ch;
    } else if (ch == '\n') {
      w += "\\n";
    } else if (ch == '\t') {
      w += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      w += hex;
    } else {
      w += ch;
    }
  }
  return w + "'";
}

}  // namespace aerobat::apps
