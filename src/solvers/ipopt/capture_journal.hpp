#pragma once
// An Ipopt journal that keeps the text of one output category in memory, so that the
// adapter can read the derivative checker's verdict instead of the console.
#include <IpJournalist.hpp>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace torq::detail {

class CaptureJournal : public Ipopt::Journal {
 public:
  CaptureJournal(Ipopt::EJournalCategory category, Ipopt::EJournalLevel level)
      : Ipopt::Journal("torq capture", Ipopt::J_NONE) {
    SetPrintLevel(category, level);
  }
  const std::string& text() const { return text_; }

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    text_ += str;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list arguments) override {
    va_list copy;
    va_copy(copy, arguments);
    const int length = std::vsnprintf(nullptr, 0, format, copy);
    va_end(copy);
    if (length <= 0) return;
    std::string buffer(static_cast<std::size_t>(length) + 1, '\0');
    std::vsnprintf(buffer.data(), buffer.size(), format, arguments);
    buffer.pop_back();
    text_ += buffer;
  }
  void FlushBufferImpl() override {}

 private:
  std::string text_;
};

}  // namespace torq::detail
