// The one way etalon writes a file: into a temporary beside the target, then renamed over it. A failed or
// interrupted write (an error, a full disk, a killed process) leaves the old file or none under the
// requested name — never a partial one — and no temporary behind when it fails with an error.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace etalon {

// Throws InputError(path, "", "cannot write: …") unless `path` can be created: its directory exists and
// `path` is not a directory itself.
void CheckWritable(const std::string& path);

// A fresh, hidden temporary path in the directory of `path` that keeps its extension (writers that choose
// the format by extension pick the right one): dir/.<stem>.tmp<pid>-<n><ext>. The file is created empty
// (exclusively), so the system's reason is reported when the directory is not writable.
std::string CreateTemporaryBeside(const std::string& path);

// Calls write(temporary) to fill a temporary beside `path`, then renames it over `path`. When `write`
// throws, the temporary is removed and an InputError is rethrown naming `path` in place of the temporary.
void WriteAtomically(const std::string& path, const std::function<void(const std::string& temporary)>& write);

// WriteAtomically of a byte string (text or binary).
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// Creates the output directory `dir` (and its parents) when missing and checks that a file can be written
// in it, before a long run rather than after it. Errors are InputError("", flag, …) naming the directory.
void PrepareOutputDirectory(const std::string& dir, const std::string& flag = "--out");

}  // namespace etalon
