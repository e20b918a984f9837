#pragma once
// OpenEXR streams over memory, so that tiles travel as bytes without touching the disk.
#include <OpenEXR/ImfIO.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace tessera {

// Collects everything OpenEXR writes (it seeks back to patch the offset table).
class MemoryOStream : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("EXR bytes") {}
  void write(const char c[], int n) override;
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t pos) override { position_ = pos; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
  uint64_t position_ = 0;
};

// Reads from bytes the caller keeps alive. Reading past the end throws Iex::InputExc, which is
// how OpenEXR learns that the data is truncated.
class MemoryIStream : public Imf::IStream {
 public:
  explicit MemoryIStream(std::string_view bytes) : Imf::IStream("EXR bytes"), bytes_(bytes) {}
  bool read(char c[], int n) override;
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t pos) override { position_ = pos; }

 private:
  std::string_view bytes_;
  uint64_t position_ = 0;
};

}  // namespace tessera
