// Writes a whole file or nothing: the content goes to a temporary file of a unique name beside
// the target, is flushed to the disk, and is then renamed over the target (and the folder
// flushed too), so a reader never sees a half-written file, not even after a power cut.
//
// Only regular files are written (docs/cli.md, "Output files"): a device node, a FIFO, a socket
// or a folder at the path is refused, never replaced. A symbolic link is written through: its
// final target is replaced (or created) and the link stays a link.
#ifndef GESIM_CORE_ATOMIC_FILE_H_
#define GESIM_CORE_ATOMIC_FILE_H_

#include <string>
#include <string_view>

namespace gesim {

// Throws InputError naming the path when it cannot be written or is not a regular file.
void WriteFileAtomically(const std::string& path, std::string_view content);

// The path WriteFileAtomically replaces for `path`: `path` itself, or the final target of the
// symbolic link(s) at `path`. Throws InputError for a loop of links.
std::string ResolveOutputPath(const std::string& path);

// Throws InputError naming `path` when something other than a regular file (or a symbolic link
// to one, or nothing) is there: lets a command refuse a bad -o before it does any work.
void RequireWritableFilePath(const std::string& path);

// Removes an earlier result at `path` (so that it cannot pass for a failed run's) when it is a
// regular file or a symbolic link; a folder, FIFO or device of that name is the user's and stays.
// Best effort: never throws.
void RemoveEarlierResult(const std::string& path);

// For writers that stream a result into a temporary file of their own (the trajectory
// writers): the permission bits the result at `target` gets (those of the file there, else
// 0666 less the umask), and the flush of `target`'s folder that makes a rename durable.
unsigned ResultFileMode(const std::string& target);
void SyncFolderOf(const std::string& target);

// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace gesim

#endif  // GESIM_CORE_ATOMIC_FILE_H_
