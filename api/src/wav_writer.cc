// Signals written as WAV files by libsndfile (service.h: WriteWavSignal), into memory through its
// virtual I/O, so a download plays and loads like a recorder's file.
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "srblab/api/service.h"

namespace srblab::api {

namespace {

// A growing in-memory file: libsndfile seeks back to fill in the header sizes when it closes.
struct GrowingFile {
  std::string bytes;
  sf_count_t position = 0;
};

sf_count_t Length(void* user) {
  return static_cast<sf_count_t>(static_cast<GrowingFile*>(user)->bytes.size());
}

sf_count_t Seek(sf_count_t offset, int whence, void* user) {
  auto* f = static_cast<GrowingFile*>(user);
  const sf_count_t size = static_cast<sf_count_t>(f->bytes.size());
  const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? f->position : size;
  if (base + offset < 0) return -1;
  f->position = base + offset;
  return f->position;
}

sf_count_t Read(void* out, sf_count_t count, void* user) {
  auto* f = static_cast<GrowingFile*>(user);
  const sf_count_t size = static_cast<sf_count_t>(f->bytes.size());
  const sf_count_t n =
      std::clamp<sf_count_t>(size - f->position, 0, std::max<sf_count_t>(count, 0));
  std::memcpy(out, f->bytes.data() + f->position, static_cast<std::size_t>(n));
  f->position += n;
  return n;
}

sf_count_t Write(const void* in, sf_count_t count, void* user) {
  auto* f = static_cast<GrowingFile*>(user);
  const std::size_t end = static_cast<std::size_t>(f->position + count);
  if (f->bytes.size() < end) f->bytes.resize(end, '\0');
  std::memcpy(f->bytes.data() + f->position, in, static_cast<std::size_t>(count));
  f->position += count;
  return count;
}

sf_count_t Tell(void* user) { return static_cast<GrowingFile*>(user)->position; }

}  // namespace

double WavFullScale(std::span<const double> samples) {
  double peak = 0;
  for (double v : samples) peak = std::max(peak, std::abs(v));
  return peak > 0 ? peak : 1;
}

std::string WriteWavSignal(std::span<const double> samples, double sample_rate_hz,
                           WavEncoding encoding, const std::string& comment) {
  const long rate = std::lround(sample_rate_hz);
  if (!(rate >= 1 && static_cast<double>(rate) == sample_rate_hz && rate <= INT32_MAX)) {
    throw ApiError(409, "no_wav_sample_rate",
                   "a WAV file's sample rate is a whole number of Hz; this signal's is " +
                       std::to_string(sample_rate_hz) + " Hz (download its CSV instead)",
                   "sample_rate_hz");
  }
  SF_INFO info{};
  info.samplerate = static_cast<int>(rate);
  info.channels = 1;
  info.format =
      SF_FORMAT_WAV | (encoding == WavEncoding::kFloat ? SF_FORMAT_FLOAT : SF_FORMAT_PCM_24);
  GrowingFile file;
  SF_VIRTUAL_IO io{Length, Seek, Read, Write, Tell};
  SNDFILE* out = sf_open_virtual(&io, SFM_WRITE, &info, &file);
  if (out == nullptr) {
    throw std::runtime_error(std::string("libsndfile cannot write a WAV: ") + sf_strerror(nullptr));
  }
  // A float WAV's PEAK chunk carries the time of writing: without it the same signal gives the
  // same bytes (a dataset's archive is reproducible from its seed).
  sf_command(out, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
  if (!comment.empty()) sf_set_string(out, SF_STR_COMMENT, comment.c_str());
  std::vector<double> scaled(samples.begin(), samples.end());
  if (encoding == WavEncoding::kPcm24) {
    const double full_scale = WavFullScale(samples);
    for (double& v : scaled) v /= full_scale;
    // libsndfile maps ±1 to ±(2²³ − 1) only with clipping on; without it +1 wraps.
    sf_command(out, SFC_SET_CLIPPING, nullptr, SF_TRUE);
  }
  const sf_count_t written =
      sf_writef_double(out, scaled.data(), static_cast<sf_count_t>(scaled.size()));
  sf_close(out);
  if (written != static_cast<sf_count_t>(scaled.size())) {
    throw std::runtime_error("libsndfile wrote " + std::to_string(written) + " of " +
                             std::to_string(scaled.size()) + " frames");
  }
  return std::move(file.bytes);
}

}  // namespace srblab::api
