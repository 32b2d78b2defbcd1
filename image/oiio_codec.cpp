// oiio_codec.cpp — libtessera_image_codec.so: image_codec.h's table through
// OpenImageIO. The only translation unit of Tessera that includes
// OpenImageIO's headers; it links no other Tessera library, so the module
// needs nothing of the executable that loads it.
#include <algorithm>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "image/image_codec.h"

namespace tessera::codec {
namespace {

// Under ThreadSanitizer, OpenImageIO's and OpenEXR's worker pools live in
// uninstrumented Debian libraries, so TSan cannot see their hand-offs and
// reports races inside them: there files are read and written, and images
// compared, on the calling thread. Elsewhere OpenImageIO keeps its defaults.
#if defined(__SANITIZE_THREAD__)
constexpr int kOiioThreads = 1;  // for ImageBufAlgo calls
#else
constexpr int kOiioThreads = 0;  // 0: OpenImageIO's own pool
#endif

void configureThreads() {
#if defined(__SANITIZE_THREAD__)
  OIIO::attribute("threads", 1);
  OIIO::attribute("exr_threads", -1);  // OpenImageIO: -1 = no OpenEXR worker threads
#endif
}

OIIO::TypeDesc toTypeDesc(PixelType t) {
  switch (t) {
    case PixelType::UInt8: return OIIO::TypeDesc::UINT8;
    case PixelType::UInt16: return OIIO::TypeDesc::UINT16;
    case PixelType::UInt32: return OIIO::TypeDesc::UINT32;
    case PixelType::Half: return OIIO::TypeDesc::HALF;
    case PixelType::Float: return OIIO::TypeDesc::FLOAT;
    case PixelType::Unknown: break;
  }
  return OIIO::TypeDesc::UNKNOWN;
}

OIIO::ImageSpec toSpec(const ImageDescription& d) {
  OIIO::ImageSpec spec(d.width, d.height, d.channels, toTypeDesc(d.format));
  if (!d.channelNames.empty()) spec.channelnames = d.channelNames;
  if (!d.channelFormats.empty()) {
    spec.channelformats.clear();
    for (PixelType t : d.channelFormats) spec.channelformats.push_back(toTypeDesc(t));
  }
  spec.alpha_channel = d.alphaChannel;
  spec.z_channel = d.zChannel;
  for (const auto& [name, value] : d.textAttributes) spec.attribute(name, value);
  for (const auto& [name, value] : d.intAttributes) spec.attribute(name, value);
  return spec;
}

WriteResult write(const WriteRequest& request) {
  WriteResult result;
  auto fail = [&](const std::string& message) {
    result.error = message;
    result.encoded.clear();
    return result;
  };
  try {
    const OIIO::ImageSpec spec = toSpec(request.description);
    std::unique_ptr<OIIO::ImageOutput> writer = OIIO::ImageOutput::create(request.destination);
    if (!writer) return fail("no OpenImageIO writer for this extension: " + OIIO::geterror());
    OIIO::Filesystem::IOVecOutput memory(result.encoded);
    const bool canUseMemory = writer->supports("ioproxy");
    result.inMemory = request.toMemory || (request.memoryIfSupported && canUseMemory);
    // Room for the worst case of a PNG (stored: the rows, a filter byte per
    // row, zlib's 5 bytes per stored block of at most 64 KiB, the chunks), so
    // the vector never grows: growing it copied the file and faulted in
    // fresh pages each time (a stored 1080p PNG took 56-100 ms of CPU, 11-16
    // ms reserved, on the loaded machine). Pages never written are never
    // touched: this costs address space, not memory.
    if (result.inMemory) {
      result.encoded.reserve(spec.image_bytes() + std::size_t(spec.height) + spec.image_bytes() / 8192 + 65536);
    }
    if (result.inMemory && !(canUseMemory && writer->set_ioproxy(&memory))) {
      return fail("OpenImageIO's writer for this format cannot write to memory");
    }
    const std::string target = result.inMemory ? request.destination : request.target;
    if (!writer->open(target, spec)) return fail("cannot open for writing: " + writer->geterror());
    const OIIO::TypeDesc dataType = toTypeDesc(request.dataType);
    auto writePixels = [&] {
      if (request.bandRows <= 0) return writer->write_image(dataType, request.pixels);
      for (int y0 = 0; y0 < spec.height; y0 += request.bandRows) {
        const int y1 = std::min(spec.height, y0 + request.bandRows);
        if (!writer->write_scanlines(y0, y1, 0, dataType, request.band(y0, y1))) return false;
      }
      return true;
    };
    if (!writePixels()) {
      const std::string error = writer->geterror();
      writer->close();
      return fail("write failed: " + error);
    }
    if (!writer->close()) return fail("write failed on close: " + writer->geterror());
  } catch (const std::bad_alloc&) {
    throw;  // the caller names the file and what was being written
  } catch (const std::exception& e) {
    return fail(std::string("OpenImageIO: ") + e.what());
  }
  return result;
}

ReadResult read(const std::string& file, bool idsAsUint32) {
  ReadResult result;
  try {
    // Without this hint OpenImageIO premultiplies colour by alpha when it
    // reads a PNG (or a TIFF with unassociated alpha): we want the stored values.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file, &config);
    if (!in) {
      result.error = "cannot read image: " + OIIO::geterror();
      return result;
    }
    const OIIO::ImageSpec& spec = in->spec();
    ImageDescription& d = result.description;
    d.width = spec.width;
    d.height = spec.height;
    d.channels = spec.nchannels;
    d.alphaChannel = spec.alpha_channel;
    d.zChannel = spec.z_channel;
    d.storedType = spec.format.c_str();
    d.channelNames = spec.channelnames;
    const std::size_t values = std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels);
    result.isIds = idsAsUint32 && spec.nchannels == 1 && spec.format == OIIO::TypeDesc::UINT32;
    bool ok = false;
    if (result.isIds) {
      d.format = PixelType::UInt32;
      result.ids.resize(values);
      ok = in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT32, result.ids.data());
    } else {
      result.pixels.resize(values);
      ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, result.pixels.data());
    }
    if (!ok) result.error = "cannot read pixels: " + in->geterror();
    in->close();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    result.error = std::string("cannot read image: OpenImageIO: ") + e.what();
  }
  return result;
}

CompareResult compare(const CompareRequest& r) {
  CompareResult out;
  const OIIO::ImageSpec spec(r.width, r.height, r.channels, OIIO::TypeDesc::FLOAT);
  // Wrap the caller's buffers, no copy (ImageBuf does not write to them).
  const OIIO::ImageBuf a(spec, const_cast<float*>(r.a)), b(spec, const_cast<float*>(r.b));
  OIIO::ROI roi;  // undefined: the whole of both images
  if (r.channelEnd >= 0) {
    roi = a.roi();
    roi.chbegin = r.channelBegin;
    roi.chend = r.channelEnd;
  }
  const OIIO::ImageBufAlgo::CompareResults c =
      OIIO::ImageBufAlgo::compare(a, b, r.failThreshold, r.warnThreshold, roi, kOiioThreads);
  out.meanError = c.meanerror;
  out.rmsError = c.rms_error;
  out.psnr = c.PSNR;
  out.maxError = c.maxerror;
  out.maxX = c.maxx;
  out.maxY = c.maxy;
  out.maxC = c.maxc;
  out.warnCount = c.nwarn;
  out.failCount = c.nfail;
  // CompareResults::error is not read: OpenImageIO 2.4 sets it on inputs
  // that compare fine (the statistics above are right: the compare tests
  // check them by hand), as Tessera's code before the module never read it.
  return out;
}

void floatToHalf(const float* in, std::uint16_t* out, std::size_t count) {
  constexpr std::size_t kChunk = std::size_t(1) << 30;  // convert_pixel_values counts in int
  for (std::size_t done = 0; done < count; done += kChunk) {
    const std::size_t n = count - done < kChunk ? count - done : kChunk;
    OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, in + done, OIIO::TypeDesc::HALF, out + done, int(n));
  }
}

constexpr Codec kTable{kCodecVersion, &write, &read, &compare, &floatToHalf};

}  // namespace
}  // namespace tessera::codec

// The module's one exported symbol (CMake builds it with hidden visibility).
extern "C" __attribute__((visibility("default"))) const tessera::codec::Codec* tessera_image_codec(int version) {
  if (version != tessera::codec::kCodecVersion) return nullptr;
  static const bool configured = [] {
    tessera::codec::configureThreads();
    return true;
  }();
  (void)configured;
  return &tessera::codec::kTable;
}
