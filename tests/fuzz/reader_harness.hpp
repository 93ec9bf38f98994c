#pragma once
// The readers of torq's input files, each as one function of a file's text, for the mutation
// test and the libFuzzer targets alike. A reader returns normally or throws InputError; any
// other outcome (another exception, a crash, a sanitizer report, a hang) is a bug.
#include <functional>
#include <string>
#include <vector>

namespace torq::fuzz {

struct Reader {
  std::string name;    // urdf, srdf, task, state, solution
  std::string source;  // the file name messages must start with
  /// Reads `text` as a file named `source`, and goes on as torq would with what it read.
  std::function<void(const std::string& text)> read;
  /// The files whose mutations it is fed: the shipped ones where torq ships some.
  std::vector<std::string> seed_texts;
};

/// The reader of that name, with its seeds (read from `source_dir`, the repository root).
Reader reader_named(const std::string& name, const std::string& source_dir);
std::vector<std::string> reader_names();

/// How a reader took one text.
struct ReaderOutcome {
  enum Kind { Read, Rejected, Failed } kind = Read;
  std::string message;  // the rejection's, or what went wrong
};

/// Runs `reader` on `text`: Read, Rejected with an InputError whose message names the file
/// ("SOURCE: ..."), or Failed (another exception, or a message without the file).
ReaderOutcome check_reader(const Reader& reader, const std::string& text);

}  // namespace torq::fuzz
