// Files that survive a crash at any instant: a kill, a full disk or a power
// loss leaves either the previous complete file or the new complete one,
// never a mixture. Used for checkpoints and every whole-file output.
#pragma once

#include <cstdio>
#include <string>

namespace ratchet {

// Writes `bytes` to path.tmp, fsyncs it, renames it over `path` and fsyncs the
// directory. On failure path.tmp is removed, `path` is untouched and a
// std::runtime_error names the file, the OS error and the likely fix. `what`
// ("checkpoint", "summary") starts the message.
void write_file_durably(const std::string& path, const std::string& bytes, const std::string& what);

// fflush + fsync of an open stream, so that what it holds is on disk before a
// checkpoint that records its length is. Throws like write_file_durably.
void sync_stream(std::FILE* f, const std::string& path);

}  // namespace ratchet
