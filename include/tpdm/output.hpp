// Outputs that never lose a file: everything tpdm writes goes to a temporary
// file in the target's folder and is renamed over the target only once it is
// complete and flushed to disk. On a failure (a full disk, a signal) the
// temporary is removed and the target is as it was: the old file, or none.
#pragma once

#include <string>
#include <string_view>

namespace tpdm {

// Writes `bytes` to `path` atomically (above); "-" is standard output, where
// a failed write (a full disk, /dev/full) is an error too. A link is
// followed: its target is replaced, the link stays. A new file gets the
// permissions of the umask, a replaced one keeps its own. Throws tpdm::Error
// (output) with the path and the reason.
void write_file_atomic(const std::string& path, std::string_view bytes);

// Removes the temporary files of the writes in progress. Async-signal-safe:
// for a signal handler (the command installs one for SIGINT, SIGTERM, SIGHUP).
void remove_partial_outputs() noexcept;

// Whether the two paths name the same existing file (through links, "./",
// hard links: the same device and inode).
bool same_file(const std::string& a, const std::string& b);

}  // namespace tpdm
