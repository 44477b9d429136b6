"""Keeping the hand-written sections of the previous REPORT.md around the generated ones."""


def level2_chunks(text):
    """[(heading or None, chunk)] split before each "## " line."""
    chunks, heading, lines = [], None, []
    for line in text.splitlines(keepends=True):
        if line.startswith("## "):
            chunks.append((heading, "".join(lines)))
            heading, lines = line.strip(), []
        lines.append(line)
    chunks.append((heading, "".join(lines)))
    return chunks


def with_hand_written(generated, previous):
    """`generated` with the "## " sections of `previous` that no generator writes (the
    engineers' measurements and analyses, e.g. pose search), each kept after the generated
    section it followed before."""
    new = level2_chunks(generated)
    written = {heading for heading, _ in new}
    after, anchor = {}, None
    for heading, chunk in level2_chunks(previous):
        if heading in written:
            anchor = heading
        elif heading is not None:
            after.setdefault(anchor, []).append(chunk)
    out = []
    for heading, chunk in new:
        out.append(chunk)
        if heading is None and None in after:
            continue
        out.extend(after.pop(heading, []))
    preamble_extra = after.pop(None, [])
    if preamble_extra:
        out[1:1] = preamble_extra
    for chunks in after.values():  # anchors no longer written: at the end
        out.extend(chunks)
    return "".join(out)
