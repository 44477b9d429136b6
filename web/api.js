// The HTTP API of spec/http.md, as the page uses it. Errors become exceptions
// carrying the server's message (for a bad query: the column and caret line).

export class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

export async function getJson(path, params = {}) {
  const query = new URLSearchParams(params).toString();
  const response = await fetch(query ? `${path}?${query}` : path);
  const body = await response.json();
  if (!response.ok) throw new ApiError(response.status, body.error || response.statusText);
  return body;
}

// Every frame of a motion ({key}) or of a synthesized result ({result}) as one
// Float32Array, frame-major: per frame the root position (x, y, z), then each
// joint's rotation (w, x, y, z). Read in ranges of at most `chunk` frames, the
// server's per-request limit.
export async function getFrames(source, frameCount, jointCount, chunk = 4096) {
  const floatsPerFrame = 3 + 4 * jointCount;
  const frames = new Float32Array(frameCount * floatsPerFrame);
  for (let start = 0; start < frameCount; start += chunk) {
    const end = Math.min(frameCount, start + chunk);
    const response = await fetch(`/api/frames?${new URLSearchParams({ ...source, start, end })}`);
    if (!response.ok) {
      const body = await response.json();
      throw new ApiError(response.status, body.error || response.statusText);
    }
    frames.set(new Float32Array(await response.arrayBuffer()), start * floatsPerFrame);
  }
  return { frames, floatsPerFrame };
}
