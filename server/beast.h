// Boost.Asio and Boost.Beast, as the server and its tests include them.
// <utility> must come first: Boost 1.74's asio/awaitable.hpp uses
// std::exchange without including it, which GCC 12 in C++20 rejects.
#pragma once

// clang-format off
#include <utility>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
// clang-format on
