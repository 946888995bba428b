// Exit codes of the gesim tool (DESIGN.md section 8).
#ifndef GESIM_APPS_GESIM_EXIT_CODES_H_
#define GESIM_APPS_GESIM_EXIT_CODES_H_

namespace gesim::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     // runtime failure: numerical or I/O
inline constexpr int kExitUsage = 2;       // bad command line
inline constexpr int kExitIncoherent = 3;  // the model fails the coherence check

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_EXIT_CODES_H_
