// The person beside the real robot: confirms the first motion, judges each attempt, resets the
// scene between rounds. A terminal implementation for real trials; a scripted one for tests and
// dry runs against the stand-in driver (never for a real arm: nobody would be watching).
#pragma once

#include <cstdio>
#include <deque>
#include <string>

namespace vgrasp::hardware {

class Operator {
 public:
  virtual ~Operator() = default;
  // A yes/no question; false on "no" or when no answer can be had (end of input).
  virtual bool ask(const std::string& question) = 0;
  // Waits until the person is ready (e.g. has reset the scene).
  virtual void wait(const std::string& message) = 0;
};

// Asks on a terminal: the question on `out`, a line from `in` ("y"/"yes" is yes).
class TerminalOperator final : public Operator {
 public:
  explicit TerminalOperator(std::FILE* in = stdin, std::FILE* out = stderr) : in_(in), out_(out) {}
  bool ask(const std::string& question) override;
  void wait(const std::string& message) override;

 private:
  std::FILE* in_;
  std::FILE* out_;
};

// Answers from a list (then `otherwise`); records every question for tests to read.
class ScriptedOperator final : public Operator {
 public:
  explicit ScriptedOperator(std::deque<bool> answers = {}, bool otherwise = true)
      : answers_(std::move(answers)), otherwise_(otherwise) {}
  bool ask(const std::string& question) override;
  void wait(const std::string& message) override { log_.push_back("wait: " + message); }
  const std::deque<std::string>& log() const { return log_; }

 private:
  std::deque<bool> answers_;
  bool otherwise_;
  std::deque<std::string> log_;
};

}  // namespace vgrasp::hardware
