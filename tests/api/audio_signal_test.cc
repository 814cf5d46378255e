// Recorder files (WAV, FLAC) as diagnose signals: ReadAudioSignal and SignalRequestFromBody on the
// files of tests/testdata/audio/, written by Python's wave module, a struct-packed RIFF header
// and the reference flac encoder (make_audio.py there). Their samples are integer sequences, so
// each decoded value is known exactly: sample / 2^(bits − 1).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr int kFrames = 2400;  // make_audio.py
constexpr double kRate = 12000;

// make_audio.py's sequences.
int64_t Pcm8(int64_t i) { return (i * 37 + 11) % 256; }
int64_t Pcm16(int64_t i) { return (i * 7919 + 13) % 65536 - 32768; }
int64_t Pcm24(int64_t i) { return (i * 104729 + 17) % (int64_t{1} << 24) - (int64_t{1} << 23); }
int64_t Pcm32(int64_t i) { return (i * 2654435761 + 19) % (int64_t{1} << 32) - (int64_t{1} << 31); }
double Float32(int64_t i) { return static_cast<double>(i % 200 - 100) / 16.0; }

std::string ReadFile(const std::string& name) {
  std::ifstream in(std::string(SRBLAB_TESTDATA_DIR) + "/audio/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ApiError AudioRefusal(const std::string& bytes, MediaType type, int channel = 0) {
  try {
    ReadAudioSignal(bytes, type, channel);
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError(0, "", "");
}

// Each PCM width decodes to its integers over 2^(bits − 1), exactly (8-bit WAV is unsigned).
TEST(ReadAudioSignal, PcmOfEveryWidthIsItsIntegersOverFullScale) {
  struct Case {
    const char* file;
    MediaType type;
    int channel;
    double (*expected)(int64_t);
    const char* encoding;
  };
  const Case cases[] = {
      {"pcm8_mono.wav", MediaType::kWav, 0, [](int64_t i) { return (Pcm8(i) - 128) / 128.0; },
       "pcm_8"},
      {"pcm16_mono.wav", MediaType::kWav, 0, [](int64_t i) { return Pcm16(i) / 32768.0; },
       "pcm_16"},
      {"pcm24_stereo.wav", MediaType::kWav, 0, [](int64_t i) { return Pcm24(i) / 8388608.0; },
       "pcm_24"},
      {"pcm24_stereo.wav", MediaType::kWav, 1,
       [](int64_t i) { return (-Pcm24(i) - 1) / 8388608.0; }, "pcm_24"},
      {"pcm32_mono.wav", MediaType::kWav, 0, [](int64_t i) { return Pcm32(i) / 2147483648.0; },
       "pcm_32"},
      {"pcm16_mono.flac", MediaType::kFlac, 0, [](int64_t i) { return Pcm16(i) / 32768.0; },
       "pcm_16"},
      {"pcm24_stereo.flac", MediaType::kFlac, 1,
       [](int64_t i) { return (-Pcm24(i) - 1) / 8388608.0; }, "pcm_24"},
  };
  for (const Case& c : cases) {
    const AudioSignal a = ReadAudioSignal(ReadFile(c.file), c.type, c.channel);
    ASSERT_EQ(a.samples.size(), static_cast<std::size_t>(kFrames)) << c.file;
    EXPECT_EQ(a.sample_rate_hz, kRate) << c.file;
    EXPECT_EQ(a.encoding, c.encoding) << c.file;
    EXPECT_TRUE(a.full_scale) << c.file;
    for (int i = 0; i < kFrames; ++i) {
      ASSERT_EQ(a.samples[i], c.expected(i))
          << c.file << " channel " << c.channel << " frame " << i;
    }
  }
}

TEST(ReadAudioSignal, FloatSamplesKeepTheirValuesBeyondFullScale) {
  const AudioSignal a = ReadAudioSignal(ReadFile("float32_mono.wav"), MediaType::kWav, 0);
  ASSERT_EQ(a.samples.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(a.encoding, "float");
  EXPECT_FALSE(a.full_scale);
  for (int i = 0; i < kFrames; ++i) ASSERT_EQ(a.samples[i], Float32(i)) << "frame " << i;
}

TEST(ReadAudioSignal, BadFilesAreRefusedSayingWhatIsWrong) {
  const ApiError truncated = AudioRefusal(ReadFile("truncated.wav"), MediaType::kWav);
  EXPECT_EQ(truncated.status(), 400);
  EXPECT_EQ(truncated.code(), "bad_audio");
  EXPECT_THAT(truncated.what(), HasSubstr("truncated"));
  EXPECT_THAT(truncated.what(), HasSubstr("2400 frames"));  // its data chunk declares all
  const ApiError truncated_flac = AudioRefusal(ReadFile("truncated.flac"), MediaType::kFlac);
  EXPECT_EQ(truncated_flac.code(), "bad_audio");
  EXPECT_THAT(truncated_flac.what(), HasSubstr("truncated"));
  const ApiError header = AudioRefusal(ReadFile("header_only.wav"), MediaType::kWav);
  EXPECT_EQ(header.code(), "bad_audio");
  EXPECT_THAT(header.what(), HasSubstr("cannot be read"));
  EXPECT_EQ(AudioRefusal(ReadFile("zero_frames.wav"), MediaType::kWav).code(), "bad_audio");
  EXPECT_THAT(AudioRefusal(ReadFile("zero_frames.wav"), MediaType::kWav).what(),
              HasSubstr("0 frames"));
  EXPECT_EQ(AudioRefusal("", MediaType::kFlac).code(), "bad_audio");
  EXPECT_EQ(AudioRefusal("0.1\n0.2\n0.3\n", MediaType::kWav).code(), "bad_audio");
  const ApiError ulaw = AudioRefusal(ReadFile("ulaw_mono.wav"), MediaType::kWav);
  EXPECT_EQ(ulaw.status(), 415);
  EXPECT_EQ(ulaw.code(), "unsupported_encoding");
  EXPECT_THAT(ulaw.what(), HasSubstr("PCM"));
}

TEST(ReadAudioSignal, AMislabelledFileNamesWhatItIs) {
  const ApiError flac_as_wav = AudioRefusal(ReadFile("mislabelled_flac.wav"), MediaType::kWav);
  EXPECT_EQ(flac_as_wav.status(), 400);
  EXPECT_EQ(flac_as_wav.code(), "media_type_mismatch");
  EXPECT_THAT(flac_as_wav.what(), HasSubstr("FLAC"));
  const ApiError wav_as_flac = AudioRefusal(ReadFile("pcm16_mono.wav"), MediaType::kFlac);
  EXPECT_EQ(wav_as_flac.code(), "media_type_mismatch");
  EXPECT_THAT(wav_as_flac.what(), HasSubstr("WAV"));
}

TEST(ReadAudioSignal, AChannelOutOfRangeNamesTheChannels) {
  const ApiError e = AudioRefusal(ReadFile("pcm24_stereo.wav"), MediaType::kWav, 2);
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.field(), "channel");
  EXPECT_THAT(e.what(), HasSubstr("0 to 1"));
  EXPECT_EQ(AudioRefusal(ReadFile("pcm16_mono.wav"), MediaType::kWav, -1).field(), "channel");
}

// 8-bit mono PCM, packed by hand: a RIFF header of 44 bytes and `frames` bytes of silence (128).
std::string Pcm8Wav(uint32_t frames) {
  auto u32 = [](uint32_t v) {
    return std::string{static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 24)};
  };
  auto u16 = [](uint16_t v) {
    return std::string{static_cast<char>(v), static_cast<char>(v >> 8)};
  };
  std::string wav = "RIFF" + u32(36 + frames) + "WAVEfmt " + u32(16) + u16(1) + u16(1) + u32(8000) +
                    u32(8000) + u16(1) + u16(8) + "data" + u32(frames);
  wav.append(frames, static_cast<char>(128));
  return wav;
}

TEST(ReadAudioSignal, MoreFramesThanTheSampleLimitIsTooLarge) {
  const ApiError e =
      AudioRefusal(Pcm8Wav(static_cast<uint32_t>(Limits::kMaxArrayLength) + 1), MediaType::kWav);
  EXPECT_EQ(e.status(), 413);
  EXPECT_EQ(e.code(), "too_many_items");
  EXPECT_EQ(ReadAudioSignal(Pcm8Wav(1000), MediaType::kWav, 0).samples.size(), 1000u);
}

TEST(SignalRequestFromBody, AudioGivesTheSignalAndTheHeaderRateAndTakesTheOtherFields) {
  const json r = SignalRequestFromBody(MediaType::kWav, ReadFile("pcm24_stereo.wav"),
                                       {{"channel", 1}, {"speed_rpm", 1796}});
  EXPECT_EQ(r["sample_rate_hz"], kRate);
  EXPECT_EQ(r["speed_rpm"], 1796);
  EXPECT_EQ(r["signal_unit"], "FS");  // fractions of full scale
  EXPECT_FALSE(r.contains("channel"));
  ASSERT_EQ(r["signal"].size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(r["signal"][5].get<double>(), (-Pcm24(5) - 1) / 8388608.0);
  // A float file's samples are in whatever unit they were recorded in: no FS default.
  EXPECT_FALSE(SignalRequestFromBody(MediaType::kWav, ReadFile("float32_mono.wav"), json::object())
                   .contains("signal_unit"));
  // The header's rate agrees with a sample_rate_hz given beside it, or the request is refused.
  EXPECT_NO_THROW(SignalRequestFromBody(MediaType::kFlac, ReadFile("pcm16_mono.flac"),
                                        {{"sample_rate_hz", 12000}}));
  try {
    SignalRequestFromBody(MediaType::kFlac, ReadFile("pcm16_mono.flac"),
                          {{"sample_rate_hz", 20000}});
    ADD_FAILURE() << "a sample rate that disagrees with the header was taken";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.code(), "conflicting_fields");
    EXPECT_EQ(e.field(), "sample_rate_hz");
  }
  try {
    SignalRequestFromBody(MediaType::kWav, ReadFile("pcm16_mono.wav"), {{"channel", "left"}});
    ADD_FAILURE() << "a channel name was taken";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.field(), "channel");
  }
}

TEST(SignalRequestFromBody, CsvGivesTheSignalAndRecognisesAnAudioFileSentAsCsv) {
  const json r = SignalRequestFromBody(MediaType::kCsv, "t,value\n0,1.5\n1,-2\n", {{"a", 1}});
  EXPECT_EQ(r["signal"], json({1.5, -2.0}));
  EXPECT_EQ(r["a"], 1);
  try {
    SignalRequestFromBody(MediaType::kCsv, ReadFile("pcm16_mono.wav"), json::object());
    ADD_FAILURE() << "a WAV body was read as CSV";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.code(), "media_type_mismatch");
    EXPECT_THAT(e.what(), HasSubstr("audio/wav"));
  }
}

}  // namespace
}  // namespace srblab::api

namespace srblab::api {
namespace {

// A stereo recording's second channel as the tachometer of the first: both decoded exactly, the
// tachometer into its own field; a channel the file lacks is refused naming tachometer_channel.
TEST(SignalRequestFromBody, AStereoFileGivesTheSignalAndItsTachometerChannel) {
  for (const auto& [file, type] : {std::pair{"pcm24_stereo.wav", MediaType::kWav},
                                   std::pair{"pcm24_stereo.flac", MediaType::kFlac}}) {
    const json r = SignalRequestFromBody(type, ReadFile(file), {{"tachometer_channel", 1}});
    EXPECT_FALSE(r.contains("tachometer_channel")) << file;
    ASSERT_EQ(r["tachometer"].size(), static_cast<std::size_t>(kFrames)) << file;
    EXPECT_EQ(r["signal"][7].get<double>(), Pcm24(7) / 8388608.0) << file;
    EXPECT_EQ(r["tachometer"][7].get<double>(), (-Pcm24(7) - 1) / 8388608.0) << file;
    try {
      SignalRequestFromBody(type, ReadFile(file), {{"tachometer_channel", 2}});
      ADD_FAILURE() << file << ": a third channel was taken";
    } catch (const ApiError& e) {
      EXPECT_EQ(e.field(), "tachometer_channel") << file;
    }
  }
}

}  // namespace
}  // namespace srblab::api
