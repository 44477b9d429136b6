// Text from input files (motion keys, joint, channel and value names, and
// messages quoting them) on its way to a terminal. Such text may hold any
// bytes; printed raw, an ESC or CSI would let a file move the cursor, retitle
// the window or rewrite what was printed before.
#pragma once

#include <string>
#include <string_view>

namespace mocapdb::cli {

// `text` with every byte a terminal could act on shown as \xNN: the C0
// controls (tab and line breaks included: one name stays on one line), DEL,
// the C1 controls U+0080..U+009F, and every byte that is not part of a
// well-formed UTF-8 sequence. A backslash becomes "\\", so the output is
// unambiguous. Other text, non-ASCII letters included, is unchanged.
std::string Printable(std::string_view text);
// The same for our own messages: line breaks ('\n') pass (a query error's
// caret line) and backslashes are not doubled (paths, quoted query text).
std::string PrintableLines(std::string_view text);
// A phase channel, value or motion key as a query writes it (QueryName: bare, or
// quoted with \" and \\), so that it can be pasted into a query; a control byte
// or broken UTF-8 still shows as \xNN (a query cannot hold one anyway).
std::string PrintableQueryName(std::string_view name);

}  // namespace mocapdb::cli
