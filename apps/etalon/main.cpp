// etalon: recognise a known object's type and pose in a photo by synthesising adaptive references.
//
// Exit codes (docs/cli.md): 0 success, 2 bad input (one line on stderr naming the file, the JSON
// path or flag, and the problem), 1 internal failure.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "etalon/core/allocator.h"
#include "etalon/core/error.h"

namespace {

// Every message is printed as exactly one line: control characters (a newline in a JSON key, in a library's
// message) are shown escaped, trailing whitespace is dropped.
std::string OneLine(std::string_view text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.remove_suffix(1);
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += ' ';
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += ch;
  }
  return out;
}

int Report(const std::string& message, int code) {
  std::cerr << "etalon: " << OneLine(message) << '\n' << std::flush;
  return code;
}

// The subcommand the user chose (for messages), or "" before one was recognised.
std::string ChosenSubcommand(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return sub->get_name();
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  etalon::KeepFreedFramesForReuse();  // frame-sized buffers reused instead of re-faulted (core/allocator.h)
  CLI::App app{
      "etalon — recognises which known object is in a photo, at which azimuth and where, by rendering\n"
      "reference images of every candidate under the photo's own capture conditions (CSG ray tracing)\n"
      "and correlating them with the photo."};
  app.set_version_flag("--version", std::string("etalon ") + ETALON_VERSION);
  app.require_subcommand(1);
  etalon::app::Action action;
  etalon::app::AddRenderCommand(app, action);
  etalon::app::AddSunCommand(app, action);
  etalon::app::AddPsfCommand(app, action);
  etalon::app::AddRecognizeCommand(app, action);
  etalon::app::AddEvaluateCommand(app, action);
  etalon::app::AddSynthCommand(app, action);
  etalon::app::AddDemoCommand(app, action);
  etalon::app::AddBenchCommand(app, action);
  // `etalon help [COMMAND [SUBCOMMAND]]` is `etalon [COMMAND [SUBCOMMAND]] --help` (rewritten below); the
  // subcommand is here so that the listings name it.
  app.add_subcommand("help", "Print the help of etalon, or of one command: etalon help [COMMAND]")->allow_extras();
  std::vector<char*> args(argv, argv + argc);
  std::string helpFlag = "--help";
  if (args.size() > 1 && std::string_view(args[1]) == "help") {
    args.erase(args.begin() + 1);
    args.push_back(helpFlag.data());
  }

  std::string commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands += (commands.empty() ? "" : ", ") + sub->get_name();
  // CLI11 would report an unknown first word as "A subcommand is required"; name it instead.
  if (args.size() > 1 && args[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(args[1]);
    if (!known)
      return Report(fmt::format("unknown command \"{}\" (expected one of: {}; see etalon --help)", args[1], commands),
                    2);
  }

  try {
    app.parse(static_cast<int>(args.size()), args.data());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string sub = ChosenSubcommand(app);
    if (sub.empty() && std::string_view(e.get_name()) == "RequiredError")
      return Report(fmt::format("a command is required (one of: {}; see etalon --help)", commands), 2);
    return Report(sub.empty() ? fmt::format("{} (see etalon --help)", e.what())
                              : fmt::format("{}: {} (see etalon {} --help)", sub, e.what(), sub),
                  2);
  }
  try {
    return action ? action() : 2;
  } catch (const etalon::InputError& e) {
    return Report(e.what(), 2);
  } catch (const std::bad_alloc&) {
    return Report("internal error: out of memory (is the image or the scene too large?)", 1);
  } catch (const std::exception& e) {
    return Report(fmt::format("internal error: {}", e.what()), 1);
  } catch (...) {
    return Report("internal error: unknown exception", 1);
  }
}
