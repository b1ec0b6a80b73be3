// Exit codes of the `uavrecon` CLI, shared by every subcommand.
#ifndef UAVRECON_CLIENT_EXIT_CODES_H_
#define UAVRECON_CLIENT_EXIT_CODES_H_

namespace uavrecon::client {

inline constexpr int kExitOk = 0;
// Anything else that went wrong (a server-side INTERNAL error, a local file that cannot be written).
inline constexpr int kExitError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitMissionFailed = 3;
inline constexpr int kExitServerUnreachable = 4;
inline constexpr int kExitNotFound = 5;
// UNAUTHENTICATED (no token, or one the server does not know) or PERMISSION_DENIED (a read
// token asked for a change).
inline constexpr int kExitNotAuthorized = 6;

}  // namespace uavrecon::client

#endif  // UAVRECON_CLIENT_EXIT_CODES_H_
