#include "vgrasp/hardware/operator.h"

#include <cctype>

namespace vgrasp::hardware {
namespace {
std::string read_line(std::FILE* in) {
  std::string s;
  for (int c; (c = std::fgetc(in)) != EOF && c != '\n';) s += static_cast<char>(c);
  return s;
}
}  // namespace

bool TerminalOperator::ask(const std::string& question) {
  for (;;) {
    std::fprintf(out_, "%s [y/n] ", question.c_str());
    std::fflush(out_);
    if (std::feof(in_)) return false;
    std::string a = read_line(in_);
    for (auto& ch : a) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (a == "y" || a == "yes") return true;
    if (a == "n" || a == "no" || std::feof(in_)) return false;
  }
}

void TerminalOperator::wait(const std::string& message) {
  std::fprintf(out_, "%s — press Enter when ready ", message.c_str());
  std::fflush(out_);
  read_line(in_);
}

bool ScriptedOperator::ask(const std::string& question) {
  log_.push_back("ask: " + question);
  if (answers_.empty()) return otherwise_;
  const bool a = answers_.front();
  answers_.pop_front();
  return a;
}

}  // namespace vgrasp::hardware
