// The limits that keep one client from holding or exhausting the server
// (spec/http.md, "Limits"). Every request is bounded in bytes, header fields
// and time before a route sees it; every connection in time and in number.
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
  // Time to receive one whole request (line, headers, body) from its first
  // byte, or on a new connection from the accept: a slow client is
  // disconnected. And the time to send one response.
  std::chrono::milliseconds read_timeout{5'000};
  std::chrono::milliseconds write_timeout{30'000};
  // How long a kept-alive connection may wait for its next request. Idle
  // connections are the first closed when the server nears max_connections.
  std::chrono::milliseconds idle_timeout{15'000};

  // Connections served at once. At the limit a new connection takes the place
  // of an idle one, else of the oldest one still sending its request from the
  // client address with the most connections; only when every connection is
  // being answered is it closed at accept.
  size_t max_connections = 256;
  // Connections one client address may hold; more are closed at accept.
  size_t max_connections_per_client = 32;
  // From this many connections on, a connection is not kept alive after its
  // response (room for new clients before any must be evicted).
  size_t keep_alive_below = 192;

  // The routes that evaluate queries or search (/api/query, /api/select,
  // /api/match, /api/features) run on this many worker threads, each with its
  // own reader of the database, so that they never hold the I/O thread; at
  // most max_queued_requests wait for a worker, a further one is 503.
  size_t workers = 2;
  size_t max_queued_requests = 16;
  // Every phase query the server evaluates (/api/query, the candidates of
  // /api/select, the filter of /api/match) stops at these (422).
  std::chrono::milliseconds max_query_time{2'000};
  size_t max_query_memory_bytes = size_t{32} << 20;

  // Frames of one /api/frames response (longer motions are read in ranges).
  uint32_t max_frames_per_request = 4096;
  // Hits of one /api/query response.
  uint32_t max_query_hits = 10'000;
  // Matches of one /api/match response (k above this is a 400), and the longest
  // one search may take (a larger budget_us is cut to this; the response then
  // says budget_exhausted).
  uint32_t max_match_results = 100;
  std::chrono::microseconds max_match_time{200'000};
  // The longest DTW loop of one /api/select (a larger budget_us is cut to it).
  std::chrono::microseconds max_select_time{2'000'000};
};

}  // namespace mocapdb::server
