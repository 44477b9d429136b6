// The limits that keep one client from holding or exhausting the server
// (spec/http.md, "Limits"). Every request is bounded in bytes, header fields
// and time before a route sees it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace mocapdb::server {

struct ServerLimits {
  // The request line and header fields together; more is 431.
  size_t max_header_bytes = 8 * 1024;
  // Header fields; more is 431.
  size_t max_header_fields = 64;
  // The API is read-only: a request body longer than this is 413.
  size_t max_body_bytes = 1024;
  // Time to receive one whole request (line, headers, body) once its first byte
  // may arrive, and to send one response: a slow client is disconnected.
  std::chrono::milliseconds read_timeout{10'000};
  std::chrono::milliseconds write_timeout{30'000};
  // Connections served at once; further ones wait in the listen backlog.
  size_t max_connections = 64;
  // Frames of one /api/frames response (longer motions are read in ranges).
  uint32_t max_frames_per_request = 4096;
  // Hits of one /api/query response.
  uint32_t max_query_hits = 10'000;
  // Matches of one /api/match response (k above this is a 400), and the longest
  // one search may take (a larger budget_us is cut to this; the response then
  // says budget_exhausted).
  uint32_t max_match_results = 100;
  std::chrono::microseconds max_match_time{200'000};
};

}  // namespace mocapdb::server
