/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * unxz for the self-extracting GPU benchmark archive (scripts/pack-gpu-bench.sh): .xz on stdin,
 * the data on stdout, exit status 0 only for a complete, intact stream. Linked statically
 * (liblzma and libc) so that it runs on a bare machine without xz-utils, where tar cannot open
 * a .tar.xz by itself.
 */
#include <lzma.h>
#include <stdio.h>
#include <unistd.h>

static int writeAll(const uint8_t* data, size_t size)
{
  while (size > 0)
  {
    const ssize_t n = write(1, data, size);
    if (n <= 0)
    {
      return 0;
    }
    data += n;
    size -= (size_t)n;
  }
  return 1;
}

int main(void)
{
  static uint8_t in[1 << 16], out[1 << 16];
  lzma_stream stream = LZMA_STREAM_INIT;
  if (lzma_stream_decoder(&stream, UINT64_MAX, LZMA_CONCATENATED) != LZMA_OK)
  {
    fputs("unxz: cannot start the decoder\n", stderr);
    return 1;
  }
  lzma_action action = LZMA_RUN;
  stream.next_out = out;
  stream.avail_out = sizeof(out);
  for (;;)
  {
    if (stream.avail_in == 0 && action == LZMA_RUN)
    {
      const ssize_t n = read(0, in, sizeof(in));
      if (n < 0)
      {
        fputs("unxz: read error\n", stderr);
        return 1;
      }
      stream.next_in = in;
      stream.avail_in = (size_t)n;
      if (n == 0)
      {
        action = LZMA_FINISH;
      }
    }
    const lzma_ret ret = lzma_code(&stream, action);
    if (stream.avail_out == 0 || ret == LZMA_STREAM_END)
    {
      if (!writeAll(out, sizeof(out) - stream.avail_out))
      {
        fputs("unxz: write error\n", stderr);
        return 1;
      }
      stream.next_out = out;
      stream.avail_out = sizeof(out);
    }
    if (ret == LZMA_STREAM_END)
    {
      lzma_end(&stream);
      return 0;
    }
    if (ret != LZMA_OK)
    {
      fprintf(stderr, "unxz: corrupt or truncated .xz data (liblzma error %d)\n", (int)ret);
      return 1;
    }
  }
}
