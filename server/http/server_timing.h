// Server-Timing (the W3C Server Timing header, shown by browsers' developer tools): the stage
// times jobs/ records for the request this thread serves (srblab/jobs/stage_timing.h), written
// as the header every response carries, in milliseconds, every stage (zeros included) and then
// total. docs/API.md "Server-Timing" describes the stages.
#pragma once

#include <string>

namespace srblab::server {

// The Server-Timing header value of this thread's request, and stops timing it ("" when no
// request is being timed).
std::string FinishServerTiming();

}  // namespace srblab::server
