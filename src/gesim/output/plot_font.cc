#include "gesim/output/plot_font.h"

#include <cairo.h>

#include <memory>

namespace gesim::output {

namespace {

// The length of the valid UTF-8 sequence starting at `at`, 0 when there is none (overlong
// encodings, surrogates and code points past U+10FFFF are invalid).
std::size_t SequenceLength(const std::string& s, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return 1;
  std::size_t n = 0;
  char32_t code = 0;
  if ((lead & 0xe0) == 0xc0) {
    n = 2, code = lead & 0x1f;
  } else if ((lead & 0xf0) == 0xe0) {
    n = 3, code = lead & 0x0f;
  } else if ((lead & 0xf8) == 0xf0) {
    n = 4, code = lead & 0x07;
  } else {
    return 0;
  }
  if (at + n > s.size()) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((byte(at + i) & 0xc0) != 0x80) return 0;
    code = (code << 6) | (byte(at + i) & 0x3f);
  }
  constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[n] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return n;
}

}  // namespace

std::string PlotText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = SequenceLength(text, at);
    if (n == 0) {
      out += '?';
      ++at;
    } else {
      out.append(text, at, n);
      at += n;
    }
  }
  return out;
}

void SelectPlotFont(cairo_t* cr, double pixel_size) {
  // fontconfig resolves the family; a machine without DejaVu gets its default sans-serif face.
  // The SVG writer names the same family, so both formats look alike.
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, pixel_size);
}

double PlotTextWidth(const std::string& text, double pixel_size) {
  // An image surface: its (hinted) metrics are the ones the PNG renderer draws with.
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), cairo_surface_destroy);
  const std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                              cairo_destroy);
  SelectPlotFont(cr.get(), pixel_size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr.get(), PlotText(text).c_str(), &extents);
  return extents.x_advance;
}

}  // namespace gesim::output

// Fontconfig keeps its parsed configuration, and Cairo the font patterns it asked fontconfig for,
// for the life of the process and never frees them (FcFini would pull fontconfig from under Qt in
// the studio), so LeakSanitizer would fail every sanitizer build's test and `gesim plot` at exit.
// These hooks, linked wherever the chart font is, suppress exactly those and keep quiet about it
// (gesim's stderr is part of what the tests check).
#if defined(__SANITIZE_ADDRESS__)
#define GESIM_LEAK_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GESIM_LEAK_SANITIZER 1
#endif
#endif
#ifdef GESIM_LEAK_SANITIZER
extern "C" const char* __lsan_default_suppressions();
// libhdf5's: its exit-time cleanup is off (trajectory_hdf5.cc: it crashes after a failed
// write), so what it keeps for the process's lifetime is still held at exit.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\nleak:libhdf5_serial.so\n";
}
extern "C" const char* __lsan_default_options();
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif
