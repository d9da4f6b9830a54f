#pragma once
// The request field a refused call names, carried beside its status as the trailing metadata
// `wheelset-invalid-field` (set by WheelsetService::handle from a ValidationError's or a
// BudgetError's field(); read by the HTTP gateway into its error JSON's "field").
//
// gRPC metadata values are printable ASCII; a field path may hold a user-typed key (a parameter
// name, an option), so the value travels percent-encoded: every byte outside 0x20..0x7E and '%'
// itself as %XX.

#include <string>
#include <string_view>

namespace wheelset::server {

inline constexpr const char* kInvalidFieldMetadata = "wheelset-invalid-field";
/// The user a call ran as (its name, encoded as above), once the call is authenticated: the HTTP
/// gateway's log line names the user as the RPC line does (the caller learns only its own name).
inline constexpr const char* kCallerMetadata = "wheelset-caller";

/// The field of the exception being handled ("" when it names none). Call inside a catch block.
std::string invalidFieldOfCurrentException();

std::string encodeMetadataText(std::string_view text);
/// The inverse of encodeMetadataText; a malformed escape is kept as it is.
std::string decodeMetadataText(std::string_view text);

}  // namespace wheelset::server
