// The sans-serif font of the charts, through Cairo (FreeType and fontconfig underneath): the
// layout measures text with it and the PNG renderer draws with it, so labels fit where the
// layout put them.
#ifndef GESIM_OUTPUT_PLOT_FONT_H_
#define GESIM_OUTPUT_PLOT_FONT_H_

#include <string>

// Cairo's own declaration of its drawing context (cairo.h), so that this header needs no Cairo
// include path: Cairo stays a private dependency of gesim::output.
typedef struct _cairo cairo_t;

namespace gesim::output {

// `text` as Cairo can draw it: Cairo takes UTF-8 only (and refuses to draw anything more once it
// meets invalid UTF-8), so each byte that is not part of a valid sequence becomes '?'.
std::string PlotText(const std::string& text);

// Selects the chart font at `pixel_size` on `cr`.
void SelectPlotFont(cairo_t* cr, double pixel_size);

// The advance of PlotText(text) in the chart font at `pixel_size`, in pixels.
double PlotTextWidth(const std::string& text, double pixel_size);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_PLOT_FONT_H_
