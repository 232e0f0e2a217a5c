// The only translation unit that includes OpenImageIO (a heavy header).
#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <system_error>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "engine/image/cpu_image.h"

namespace relume {

size_t pixel_type_size(PixelType type) {
  switch (type) {
    case PixelType::u8: return 1;
    case PixelType::u16: return 2;
    case PixelType::f32: return 4;
  }
  return 1;
}

CpuImage CpuImage::make(uint32_t width, uint32_t height, uint32_t channels, PixelType type) {
  CpuImage image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.type = type;
  image.pixels.resize(size_t(width) * height * channels * pixel_type_size(type));
  return image;
}

namespace {

OIIO::TypeDesc oiio_type(PixelType type) {
  switch (type) {
    case PixelType::u8: return OIIO::TypeDesc::UINT8;
    case PixelType::u16: return OIIO::TypeDesc::UINT16;
    case PixelType::f32: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UINT8;
}

}  // namespace

void write_image_file(const std::filesystem::path& path, const CpuImage& image, const ImageWriteOptions& options) {
  if (image.width == 0 || image.height == 0 || image.channels == 0 || image.channels > 4)
    throw ImageFileError(path, "cannot write an image of " + std::to_string(image.width) + "x" +
                                   std::to_string(image.height) + "x" + std::to_string(image.channels));
  if (image.pixels.size() != size_t(image.height) * image.row_bytes())
    throw ImageFileError(path, "pixel buffer size does not match the image dimensions");

  // The temporary keeps the real extension last, so OpenImageIO picks the same format for it.
  std::filesystem::path temp = path.parent_path() / (".tmp-" + path.filename().string());
  std::string temp_name = temp.string();
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path.string());
  if (!out) throw ImageFileError(path, "no image writer for this extension: " + OIIO::geterror());
  OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), oiio_type(image.type));
  // Deterministic output: no timestamps or software tags that change between runs.
  spec.attribute("oiio:ColorSpace", "");
  // Our alpha is straight (unassociated): without this the PNG writer divides colour by alpha.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("Software", kWriterTag);
  if (options.png_compression >= 0) spec.attribute("png:compressionLevel", std::min(options.png_compression, 9));
  if (!out->open(temp_name, spec))
    throw ImageFileError(path, "cannot open for writing: " + out->geterror(), ErrorKind::io);
  bool ok = out->write_image(oiio_type(image.type), image.pixels.data());
  ok = out->close() && ok;
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw ImageFileError(path, "writing failed: " + out->geterror(), ErrorKind::io);
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw ImageFileError(path, "cannot move the finished file into place: " + ec.message(), ErrorKind::io);
  }
}

std::vector<std::byte> encode_png_memory(const CpuImage& image, const std::string& label) {
  if (image.width == 0 || image.height == 0 || image.channels == 0 || image.channels > 4 ||
      image.type == PixelType::f32 || image.pixels.size() != size_t(image.height) * image.row_bytes())
    throw ImageFileError(label, "cannot encode an image of " + std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + "x" + std::to_string(image.channels) + " as PNG");
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create("png");
  if (!out || !out->set_ioproxy(&proxy)) throw ImageFileError(label, "no in-memory PNG writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), oiio_type(image.type));
  spec.attribute("oiio:ColorSpace", "");
  spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("Software", kWriterTag);
  bool ok = out->open("memory.png", spec) && out->write_image(oiio_type(image.type), image.pixels.data());
  ok = out->close() && ok;
  if (!ok) throw ImageFileError(label, "PNG encoding failed: " + out->geterror(), ErrorKind::io);
  std::vector<std::byte> result(bytes.size());
  std::memcpy(result.data(), bytes.data(), bytes.size());
  return result;
}

namespace {

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

enum class PngSignature { unopenable, wrong, right };

// Checked by us before OpenImageIO's PNG reader sees the file (it is never asked to sniff formats).
PngSignature png_signature(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return PngSignature::unopenable;
  std::array<unsigned char, 8> signature{};
  file.read(reinterpret_cast<char*>(signature.data()), signature.size());
  return file.gcount() == 8 && signature == kPngSignature ? PngSignature::right : PngSignature::wrong;
}

}  // namespace

namespace {
// Names the limit when the bound is the process's image_side (a caller may have set its own).
std::string side_hint(const ReadLimits& limits) {
  return limits.max_dimension == current_limits().image_side ? " (" + limit_hint("image_side", limits.max_dimension) + ")"
                                                             : std::string();
}
}  // namespace

bool is_png_written_by_relume(const std::filesystem::path& path) {
  if (png_signature(path) != PngSignature::right) return false;
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create("png");
  OIIO::ImageSpec spec;
  if (!in || !in->open(path.string(), spec)) return false;  // the header alone: no pixels are decoded
  return spec.get_string_attribute("Software") == kWriterTag;
}

CpuImage read_png_file(const std::filesystem::path& path, const ReadLimits& limits) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw ImageFileError(path, "is not a regular file (a folder, FIFO or device)");
  const uint64_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > current_limits().file_bytes)
    throw ImageFileError(path, "the file is " + std::to_string(bytes) + " bytes, above " +
                                   limit_hint("file_bytes", current_limits().file_bytes));
  switch (png_signature(path)) {
    case PngSignature::unopenable: throw ImageFileError(path, "cannot open");
    case PngSignature::wrong: throw ImageFileError(path, "not a PNG file (bad signature)");
    case PngSignature::right: break;
  }

  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep straight alpha as stored
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create("png");
  OIIO::ImageSpec spec;
  if (!in || !in->open(path.string(), spec, config))
    throw ImageFileError(path, "cannot decode: " + (in ? in->geterror() : OIIO::geterror()));
  if (spec.width <= 0 || spec.height <= 0 || uint32_t(spec.width) > limits.max_dimension ||
      uint32_t(spec.height) > limits.max_dimension)
    throw ImageFileError(path, "image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                                   " is outside 1.." + std::to_string(limits.max_dimension) + side_hint(limits));
  if ((limits.max_width && uint32_t(spec.width) > limits.max_width) ||
      (limits.max_height && uint32_t(spec.height) > limits.max_height))
    throw ImageTooLargeError(path, uint32_t(spec.width), uint32_t(spec.height), limits.max_width, limits.max_height);
  if (spec.nchannels < 1 || spec.nchannels > 4)
    throw ImageFileError(path, std::to_string(spec.nchannels) + " channels (1 to 4 are supported)");
  PixelType type = spec.format.size() > 1 ? PixelType::u16 : PixelType::u8;
  CpuImage image = CpuImage::make(uint32_t(spec.width), uint32_t(spec.height), uint32_t(spec.nchannels), type);
  if (!in->read_image(0, 0, 0, spec.nchannels, oiio_type(type), image.pixels.data()))
    throw ImageFileError(path, "cannot decode pixels: " + in->geterror());
  return image;
}

CpuImage decode_image_memory(std::span<const std::byte> bytes, const std::string& label, const ReadLimits& limits) {
  // Readers are picked by us from the magic bytes, never by OpenImageIO's sniffing; no fallback to the
  // other readers (several have open CVEs in 2.4, see docs/MEASURED.md).
  static const bool no_fallback = OIIO::attribute("try_all_readers", 0);
  (void)no_fallback;
  static constexpr std::array<unsigned char, 3> kJpeg = {0xff, 0xd8, 0xff};
  auto starts_with = [&](const auto& magic) {
    return bytes.size() >= magic.size() && std::memcmp(bytes.data(), magic.data(), magic.size()) == 0;
  };
  const char* format = starts_with(kPngSignature) ? "png" : starts_with(kJpeg) ? "jpeg" : nullptr;
  if (!format) throw ImageFileError(label, "not a PNG or JPEG image (bad signature)");

  OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
  void* proxy_pointer = &proxy;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);                          // keep straight alpha as stored
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_pointer);  // read from memory, not a file
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create(format, false, &config);
  OIIO::ImageSpec spec;
  if (!in || !in->open(std::string("memory.") + format, spec, config))
    throw ImageFileError(label,
                         std::string("cannot decode ") + format + ": " + (in ? in->geterror() : OIIO::geterror()));
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || uint32_t(spec.width) > limits.max_dimension ||
      uint32_t(spec.height) > limits.max_dimension)
    throw ImageFileError(label, "image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                                    " is outside 1.." + std::to_string(limits.max_dimension) + side_hint(limits));
  if (spec.nchannels < 1 || spec.nchannels > 4)
    throw ImageFileError(label, std::to_string(spec.nchannels) + " channels (1 to 4 are supported)");

  uint32_t width = uint32_t(spec.width), height = uint32_t(spec.height), channels = uint32_t(spec.nchannels);
  std::vector<unsigned char> stored(size_t(width) * height * channels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, stored.data()))
    throw ImageFileError(label, "cannot decode pixels: " + in->geterror());

  // Grey, grey + alpha, RGB and RGBA all become RGBA8.
  CpuImage image = CpuImage::make(width, height, 4, PixelType::u8);
  for (size_t i = 0, n = size_t(width) * height; i < n; ++i) {
    const unsigned char* src = stored.data() + i * channels;
    std::byte* dst = image.pixels.data() + i * 4;
    unsigned char rgba[4] = {src[0], src[0], src[0], 255};
    if (channels == 2) rgba[3] = src[1];
    if (channels >= 3) rgba[1] = src[1], rgba[2] = src[2];
    if (channels == 4) rgba[3] = src[3];
    for (int c = 0; c < 4; ++c) dst[c] = std::byte(rgba[c]);
  }
  return image;
}

}  // namespace relume
