// Measured signals sent as recorder files (WAV, FLAC) or CSV rather than JSON (service.h:
// ReadAudioSignal, SignalRequestFromBody). Recorder files are decoded by libsndfile through its
// virtual I/O from the request's bytes: no temporary file, no parser of our own.
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "srblab/api/service.h"

namespace srblab::api {

using nlohmann::json;

namespace {

// Samples (frames × channels) decoded per sf_readf_double call: bounds the interleaved buffer of
// a many-channel file (libsndfile takes up to 1024 channels) to 512 KiB.
constexpr sf_count_t kSamplesPerRead = 65536;
// A data chunk size a recorder writes while it cannot know the length yet (streaming); such a
// file is read to its end, as libsndfile does.
constexpr sf_count_t kUnknownChunkSize = 0xFFFFFFFF;

// The request body as a read-only file for sf_open_virtual.
struct MemoryFile {
  const char* data;
  sf_count_t size;
  sf_count_t position = 0;
};

sf_count_t FileLength(void* user) { return static_cast<MemoryFile*>(user)->size; }

sf_count_t FileSeek(sf_count_t offset, int whence, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? f->position : f->size;
  const sf_count_t target = base + offset;
  if (target < 0 || target > f->size) return -1;
  f->position = target;
  return target;
}

sf_count_t FileRead(void* out, sf_count_t count, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const sf_count_t n =
      std::clamp<sf_count_t>(f->size - f->position, 0, std::max<sf_count_t>(count, 0));
  std::memcpy(out, f->data + f->position, static_cast<std::size_t>(n));
  f->position += n;
  return n;
}

sf_count_t FileWrite(const void*, sf_count_t, void*) { return 0; }
sf_count_t FileTell(void* user) { return static_cast<MemoryFile*>(user)->position; }

const char* TypeName(MediaType type) { return type == MediaType::kFlac ? "FLAC" : "WAV"; }

bool IsContainerOf(MediaType type, int major) {
  if (type == MediaType::kFlac) return major == SF_FORMAT_FLAC;
  return major == SF_FORMAT_WAV || major == SF_FORMAT_WAVEX;
}

// libsndfile's name of a major format ("AIFF (Apple/SGI)").
std::string FormatName(int major) {
  SF_FORMAT_INFO info{};
  info.format = major;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) != 0 || info.name == nullptr) {
    return "an unknown format";
  }
  return info.name;
}

// libsndfile's name of a sample encoding ("U-Law").
std::string SubtypeName(int subtype) {
  SF_FORMAT_INFO info{};
  info.format = subtype;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) != 0 || info.name == nullptr) {
    return "of an unknown encoding";
  }
  return std::string("encoded as ") + info.name;
}

// Our name of a sample encoding, "" for one we do not take (compressed or companded).
std::string EncodingName(int subtype) {
  switch (subtype) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8:
      return "pcm_8";
    case SF_FORMAT_PCM_16:
      return "pcm_16";
    case SF_FORMAT_PCM_24:
      return "pcm_24";
    case SF_FORMAT_PCM_32:
      return "pcm_32";
    case SF_FORMAT_FLOAT:
      return "float";
    case SF_FORMAT_DOUBLE:
      return "double";
  }
  return "";
}

[[noreturn]] void BadAudio(MediaType type, const std::string& what) {
  throw ApiError(400, "bad_audio", std::string("the ") + TypeName(type) + " body " + what,
                 "signal");
}

// The frames the file's data chunk declares, when libsndfile can list its chunks (RIFF) and the
// size is a real one; else -1. libsndfile reads a truncated WAV to the end of the bytes there
// are, so a shorter file is told from a complete one by this size.
sf_count_t DeclaredFrames(SNDFILE* file, const SF_INFO& info, int bytes_per_sample) {
  SF_CHUNK_INFO wanted{};
  std::strcpy(wanted.id, "data");
  wanted.id_size = 4;
  SF_CHUNK_ITERATOR* it = sf_get_chunk_iterator(file, &wanted);
  if (it == nullptr) return -1;
  SF_CHUNK_INFO found{};
  if (sf_get_chunk_size(it, &found) != SF_ERR_NO_ERROR) return -1;
  const sf_count_t bytes = static_cast<sf_count_t>(found.datalen);
  if (bytes <= 0 || bytes >= kUnknownChunkSize) return -1;
  return bytes / (static_cast<sf_count_t>(bytes_per_sample) * info.channels);
}

int BytesPerSample(int subtype) {
  switch (subtype) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8:
      return 1;
    case SF_FORMAT_PCM_16:
      return 2;
    case SF_FORMAT_PCM_24:
      return 3;
    case SF_FORMAT_DOUBLE:
      return 8;
  }
  return 4;
}

class SoundFile {
 public:
  SoundFile(const std::string& body, MediaType type)
      : memory_{body.data(), static_cast<sf_count_t>(body.size())} {
    SF_VIRTUAL_IO io{FileLength, FileSeek, FileRead, FileWrite, FileTell};
    file_ = sf_open_virtual(&io, SFM_READ, &info_, &memory_);
    if (file_ == nullptr) {
      BadAudio(type, std::string("cannot be read (") + sf_strerror(nullptr) +
                         "): send a complete " + TypeName(type) + " file");
    }
  }
  ~SoundFile() { sf_close(file_); }
  SoundFile(const SoundFile&) = delete;
  SoundFile& operator=(const SoundFile&) = delete;

  SNDFILE* get() const { return file_; }
  const SF_INFO& info() const { return info_; }

 private:
  MemoryFile memory_;
  SF_INFO info_{};
  SNDFILE* file_ = nullptr;
};

// The frames of one channel, decoded a block at a time.
std::vector<double> ReadChannel(const SoundFile& file, MediaType type, int channel) {
  const SF_INFO& info = file.info();
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(info.frames));
  const sf_count_t frames_per_read = std::max<sf_count_t>(1, kSamplesPerRead / info.channels);
  std::vector<double> block(static_cast<std::size_t>(frames_per_read * info.channels));
  while (static_cast<sf_count_t>(out.size()) < info.frames) {
    const sf_count_t want =
        std::min(frames_per_read, info.frames - static_cast<sf_count_t>(out.size()));
    const sf_count_t got = sf_readf_double(file.get(), block.data(), want);
    for (sf_count_t i = 0; i < got; ++i) out.push_back(block[i * info.channels + channel]);
    if (got < want) {
      BadAudio(type, "is truncated: its header declares " + std::to_string(info.frames) +
                         " frames, " + std::to_string(out.size()) + " could be decoded (" +
                         sf_strerror(file.get()) + ")");
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(out[i])) {
      BadAudio(type,
               "holds a sample that is not a finite number (frame " + std::to_string(i) + ")");
    }
  }
  return out;
}

}  // namespace

AudioSignal ReadAudioSignal(const std::string& body, MediaType type, int channel) {
  if (body.empty()) BadAudio(type, "is empty");
  const SoundFile file(body, type);
  const SF_INFO& info = file.info();
  const int major = info.format & SF_FORMAT_TYPEMASK, subtype = info.format & SF_FORMAT_SUBMASK;
  if (!IsContainerOf(type, major)) {
    throw ApiError(400, "media_type_mismatch",
                   std::string("Content-Type says ") + TypeName(type) + " but the body is " +
                       FormatName(major) + "; send the Content-Type of what it is",
                   "signal");
  }
  AudioSignal out;
  out.encoding = EncodingName(subtype);
  if (out.encoding.empty()) {
    throw ApiError(415, "unsupported_encoding",
                   std::string("the ") + TypeName(type) + " samples are " + SubtypeName(subtype) +
                       ", which is not read here; send PCM 8/16/24/32-bit or float samples",
                   "signal");
  }
  out.full_scale = subtype != SF_FORMAT_FLOAT && subtype != SF_FORMAT_DOUBLE;
  out.channels = info.channels;
  out.sample_rate_hz = info.samplerate;
  if (channel < 0 || channel >= info.channels) {
    throw ApiError(400, "out_of_range",
                   "channel: " + std::to_string(channel) + " is not a channel of this " +
                       TypeName(type) + " file, which has " + std::to_string(info.channels) +
                       " (0 to " + std::to_string(info.channels - 1) + ")",
                   "channel");
  }
  if (info.frames <= 0) BadAudio(type, "holds no samples (0 frames)");
  if (info.frames > static_cast<sf_count_t>(Limits::kMaxArrayLength)) {
    throw ApiError(413, "too_many_items",
                   "signal: the " + std::string(TypeName(type)) + " file holds " +
                       std::to_string(info.frames) + " frames, at most " +
                       std::to_string(Limits::kMaxArrayLength) + " allowed",
                   "signal");
  }
  const sf_count_t declared = DeclaredFrames(file.get(), info, BytesPerSample(subtype));
  if (declared > info.frames) {
    BadAudio(type, "is truncated: its data chunk declares " + std::to_string(declared) +
                       " frames, the body holds " + std::to_string(info.frames));
  }
  out.samples = ReadChannel(file, type, channel);
  return out;
}

namespace {

// fields[name] as a 0-based channel index (erased from fields), or fallback when absent; −1 for
// an index no file has (refused by the reader, naming the field).
int ChannelField(json& fields, const char* name, const char* what, int fallback) {
  if (!fields.contains(name)) return fallback;
  const json& c = fields[name];
  if (!c.is_number_integer() && !c.is_number_unsigned()) {
    throw ApiError(400, "wrong_type",
                   std::string(name) + ": expected the 0-based index of one channel of the " +
                       what + ", got " + c.dump(),
                   name);
  }
  const long long v = c.get<long long>();
  fields.erase(name);
  return v < 0 || v > 1 << 20 ? -1 : static_cast<int>(v);
}

// Columns of a CSV body of numbers separated by ',', ';' or tabs (a header line allowed), for a
// record with a tachometer column. @throws ApiError 400 naming the line that does not parse.
std::vector<std::vector<double>> ParseCsvColumns(const std::string& body) {
  std::vector<std::vector<double>> columns;
  std::size_t start = 0, line_number = 0;
  while (start < body.size()) {
    std::size_t end = body.find('\n', start);
    if (end == std::string::npos) end = body.size();
    std::string line = body.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<double> row;
    bool numbers = true;
    std::size_t from = 0;
    while (from <= line.size()) {
      std::size_t to = line.find_first_of(",;\t", from);
      if (to == std::string::npos) to = line.size();
      std::string cell = line.substr(from, to - from);
      cell.erase(0, cell.find_first_not_of(" "));
      cell.erase(cell.find_last_not_of(" ") + 1);
      char* parsed = nullptr;
      const double v = std::strtod(cell.c_str(), &parsed);
      if (cell.empty() || parsed != cell.c_str() + cell.size() || !std::isfinite(v))
        numbers = false;
      row.push_back(v);
      from = to + 1;
    }
    if (!numbers && columns.empty() && line_number == 1) continue;  // a header line
    if (!numbers || (!columns.empty() && row.size() != columns.size())) {
      throw ApiError(400, "bad_csv",
                     "line " + std::to_string(line_number) +
                         ": expected as many finite numbers as the first row's columns",
                     "signal");
    }
    if (columns.empty()) columns.resize(row.size());
    if (columns[0].size() >= Limits::kMaxArrayLength) {
      throw ApiError(413, "too_many_items",
                     "signal longer than " + std::to_string(Limits::kMaxArrayLength) + " samples",
                     "signal");
    }
    for (std::size_t c = 0; c < row.size(); ++c) columns[c].push_back(row[c]);
  }
  return columns;
}

// A CSV record with a tachometer column: the signal is column `channel` (default: the last
// column that is not the tachometer).
json CsvRequestWithTachometer(const std::string& body, json fields) {
  const int tachometer = ChannelField(fields, "tachometer_channel", "CSV body", -1);
  const std::vector<std::vector<double>> columns = ParseCsvColumns(body);
  const int count = static_cast<int>(columns.size());
  int last = count - 1;
  if (last == tachometer) --last;
  const int signal = ChannelField(fields, "channel", "CSV body", last);
  for (const auto& [index, name] :
       {std::pair{tachometer, "tachometer_channel"}, std::pair{signal, "channel"}}) {
    if (index < 0 || index >= count) {
      throw ApiError(
          400, "out_of_range",
          std::string(name) + ": not a column of this CSV body, which has " + std::to_string(count),
          name);
    }
  }
  fields["signal"] = columns[signal];
  fields["tachometer"] = columns[tachometer];
  return fields;
}

}  // namespace

json SignalRequestFromBody(MediaType type, const std::string& body, json fields) {
  if (!fields.is_object()) fields = json::object();
  if (type == MediaType::kCsv) {
    const std::string head = body.substr(0, 4);
    if (head == "RIFF" || head == "fLaC") {
      throw ApiError(400, "media_type_mismatch",
                     std::string("Content-Type says text/csv but the body is a ") +
                         (head == "RIFF" ? "WAV" : "FLAC") + " file; send -H 'Content-Type: " +
                         (head == "RIFF" ? "audio/wav" : "audio/flac") + "'",
                     "signal");
    }
    if (fields.contains("tachometer_channel")) return CsvRequestWithTachometer(body, fields);
    fields["signal"] = ParseCsvSignal(body);
    return fields;
  }
  if (type != MediaType::kWav && type != MediaType::kFlac) {
    throw ApiError(415, "unsupported_media_type", "not a signal media type", "");
  }
  const std::string what = std::string(TypeName(type)) + " file";
  const int channel = ChannelField(fields, "channel", what.c_str(), 0);
  const int tachometer = ChannelField(fields, "tachometer_channel", what.c_str(), -2);
  AudioSignal audio = ReadAudioSignal(body, type, channel);
  if (tachometer != -2) {
    try {
      fields["tachometer"] = ReadAudioSignal(body, type, tachometer).samples;
    } catch (const ApiError& e) {
      if (e.field() != "channel") throw;
      throw ApiError(e.status(), e.code(), std::string("tachometer_") + e.what(),
                     "tachometer_channel");
    }
  }
  if (fields.contains("sample_rate_hz")) {
    const json& rate = fields["sample_rate_hz"];
    if (!rate.is_number() || rate.get<double>() != audio.sample_rate_hz) {
      throw ApiError(400, "conflicting_fields",
                     "sample_rate_hz: the " + std::string(TypeName(type)) + " header says " +
                         std::to_string(static_cast<long long>(audio.sample_rate_hz)) +
                         " Hz; leave sample_rate_hz out (the header gives it) or make it agree",
                     "sample_rate_hz");
    }
  }
  fields["sample_rate_hz"] = audio.sample_rate_hz;
  if (audio.full_scale && !fields.contains("signal_unit")) fields["signal_unit"] = "FS";
  fields["signal"] = std::move(audio.samples);
  return fields;
}

}  // namespace srblab::api
