"""A delaying HTTP proxy on loopback, for reading a database by URL with the latency of a far
server (this machine's kernel has no netem queueing discipline): each request waits DELAY_MS
before it goes on to the server on UPSTREAM_PORT; responses come back as they are.

  /usr/bin/python3 bench/python/delaying_proxy.py UPSTREAM_PORT DELAY_MS

prints the port it listens on (127.0.0.1), then serves until killed. A request is a head
ending in a blank line (the range GETs of a reader have no body); requests that arrive together
on one connection wait DELAY_MS each."""

import asyncio
import sys


async def _requests_delayed(client, upstream, delay):
    try:
        while data := await client.read(65536):
            await asyncio.sleep(delay * max(1, data.count(b"\r\n\r\n")))
            upstream.write(data)
            await upstream.drain()
    finally:
        upstream.close()


async def _responses(upstream, client):
    try:
        while data := await upstream.read(65536):
            client.write(data)
            await client.drain()
    finally:
        client.close()


async def _serve(upstream_port, delay):
    async def connection(client_reader, client_writer):
        try:
            upstream_reader, upstream_writer = await asyncio.open_connection("127.0.0.1",
                                                                             upstream_port)
        except OSError:
            client_writer.close()
            return
        await asyncio.gather(_requests_delayed(client_reader, upstream_writer, delay),
                             _responses(upstream_reader, client_writer),
                             return_exceptions=True)

    server = await asyncio.start_server(connection, "127.0.0.1", 0)
    print(server.sockets[0].getsockname()[1], flush=True)
    async with server:
        await server.serve_forever()


if __name__ == "__main__":
    asyncio.run(_serve(int(sys.argv[1]), float(sys.argv[2]) / 1000.0))
