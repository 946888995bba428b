// Writes a whole file or nothing: the content goes to a temporary file beside the target, which
// is then renamed over it, so a reader never sees a half-written file.
#ifndef GESIM_CORE_ATOMIC_FILE_H_
#define GESIM_CORE_ATOMIC_FILE_H_

#include <string>
#include <string_view>

namespace gesim {

// Throws InputError naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, std::string_view content);

// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace gesim

#endif  // GESIM_CORE_ATOMIC_FILE_H_
