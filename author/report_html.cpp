// The HTML validation report, built from the validation's verdicts.

#include "author/report_html.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "media/face_image.h"
#include "render/render.h"
#include "rig/deform.h"
#include "rig/vocab/format.h"
#include "rig/vocab/html.h"

namespace oris::author {
namespace {

std::string dim_name(LipDim d) { return std::string(kLipDimNames[static_cast<std::size_t>(d)]); }

std::string png_data_uri(const render::Image& img) {
    return "data:image/png;base64," + base64(render::encode_png(img));
}

//! Bar chart of each checked entry's worst |residual|, with the tolerance line.
void residual_chart(std::ostringstream& h, const Validation& v) {
    double max_mm = v.tolerance_mm;
    for (const auto& r : v.verdicts)
        if (r.checked) max_mm = std::max(max_mm, r.worst_mm);
    const int bar_h = 14, label_w = 90, chart_w = 520;
    h << "<h2>Worst residual per entry (mm)</h2>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\""
      << label_w + chart_w + 60 << "\" height=\"" << v.checked * bar_h + 30
      << "\" font-size=\"11\" font-family=\"sans-serif\">\n";
    int y = 0;
    for (const auto& r : v.verdicts) {
        if (!r.checked) continue;
        const double w = chart_w * r.worst_mm / max_mm;
        h << "<text x=\"" << label_w - 4 << "\" y=\"" << y + 11 << "\" text-anchor=\"end\">"
          << html_escape(r.name) << "</text><rect x=\"" << label_w << "\" y=\"" << y + 2
          << "\" width=\"" << fixed(std::max(w, 0.5), 1) << "\" height=\"" << bar_h - 3
          << "\" fill=\"" << (r.pass ? "#4a9d4a" : "#c83c3c") << "\"/><text x=\""
          << general(label_w + w + 4) << "\" y=\"" << y + 11 << "\">" << fixed(r.worst_mm, 2)
          << " " << dim_name(r.worst_dim) << "</text>\n";
        y += bar_h;
    }
    const std::string tol_x = fixed(label_w + chart_w * v.tolerance_mm / max_mm, 1);
    h << "<line x1=\"" << tol_x << "\" y1=\"0\" x2=\"" << tol_x << "\" y2=\"" << y
      << "\" stroke=\"#333\" stroke-dasharray=\"4 3\"/><text x=\"" << tol_x << "\" y=\"" << y + 14
      << "\" text-anchor=\"middle\">tolerance " << fixed(v.tolerance_mm, 2)
      << " mm</text>\n</svg>\n";
}

void dimension_table(std::ostringstream& h, const Verdict& r, double tolerance_mm) {
    h << "<table><tr><th>dimension</th><th>target mm</th><th>achieved mm</th><th>residual "
         "mm</th></tr>";
    for (int i = 0; i < kLipDimCount; ++i) {
        const auto d = static_cast<LipDim>(i);
        if (!r.target[d]) continue;
        const bool bad = std::abs(*r.residual[d]) > tolerance_mm;
        h << "<tr" << (bad ? " class=fail" : "") << "><td style=\"text-align:left\">"
          << dim_name(d) << "</td><td>" << fixed(*r.target[d], 2) << "</td><td>"
          << fixed(*r.achieved[d], 2) << "</td><td>" << fixed(*r.residual[d], 2) << "</td></tr>";
    }
    h << "</table>";
}

void contractions_line(std::ostringstream& h, const Activations& a) {
    h << "<p style=\"font-size:12px\">contractions: ";
    bool any = false;
    for (int i = 0; i < kActuatorCount; ++i)
        if (a[i] != 0) {
            h << (any ? ", " : "") << kActuatorNames[static_cast<std::size_t>(i)] << " "
              << fixed(a[i], 2);
            any = true;
        }
    h << (any ? "" : "none (rest)") << "</p>";
}

}  // namespace

std::string validation_report_html(const Validation& v,
                                   const std::string& library_name,
                                   const rig::RiggedFace& face,
                                   int width,
                                   int height) {
    return validation_report_html(v, library_name, face, width, height, {});
}

std::string validation_report_html(const Validation& v,
                                   const std::string& library_name,
                                   const rig::RiggedFace& face,
                                   int width,
                                   int height,
                                   const std::map<std::string, EntryFrames>& frames) {
    render::Renderer renderer(width, height);
    const rig::Deformer deformer(face.rig, face.mesh);
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>oris validate: "
      << html_escape(library_name)
      << "</title>\n<style>body{font-family:sans-serif;margin:1.5em;background:#fafafa}"
         "table{border-collapse:collapse}td,th{padding:2px 8px;border-bottom:1px solid "
         "#ddd;font-size:13px;text-align:right}"
         ".entry{display:flex;gap:1em;align-items:flex-start;margin:1em "
         "0;padding:.5em;background:#fff;border:1px solid #ccc}"
         ".fail{color:#b00}.pass{color:#070}img{border:1px solid #999}</style></head><body>\n";
    h << "<h1>oris validate</h1><p>Library <code>" << html_escape(library_name)
      << "</code> on rig <code>" << html_escape(face.rig.id) << "</code>, tolerance "
      << fixed(v.tolerance_mm, 2) << " mm: <b>" << v.passed << " of " << v.checked << " pass</b>"
      << (v.failed ? ", <span class=fail>" + std::to_string(v.failed) + " fail</span>" : "")
      << ". Worst entries first.</p>\n";
    residual_chart(h, v);
    h << "<h2>Entries</h2>\n";
    std::vector<glm::dvec3> posed;
    for (const auto& r : v.verdicts) {
        h << "<div class=entry><div><h3 class=" << (r.checked ? (r.pass ? "pass" : "fail") : "")
          << ">" << html_escape(r.name) << (r.viseme ? " (viseme)" : " (emotion)") << ": "
          << (r.checked ? (r.pass ? "pass" : "FAIL") : "not checked") << "</h3>";
        deformer.pose(r.contractions, posed);
        h << "<img alt=\"front\" src=\""
          << png_data_uri(media::render_face(renderer, face, posed, render::View::Front, false))
          << "\"> <img alt=\"profile\" src=\""
          << png_data_uri(media::render_face(renderer, face, posed, render::View::Profile, false))
          << "\">";
        if (const auto it = frames.find(r.name); it != frames.end() && !it->second.images.empty()) {
            h << "<p style=\"font-size:12px;margin:.3em 0\">video key frames it was pooled from:</p>";
            for (std::size_t i = 0; i < it->second.images.size(); ++i) {
                const std::string cap = i < it->second.captions.size() ? it->second.captions[i] : "";
                h << "<img alt=\"" << html_escape(cap) << "\" title=\"" << html_escape(cap) << "\" src=\""
                  << png_data_uri(it->second.images[i]) << "\"> ";
            }
        }
        h << "</div><div>";
        if (r.checked)
            dimension_table(h, r, v.tolerance_mm);
        else
            h << "<p>" << html_escape(r.why) << "</p>";
        contractions_line(h, r.contractions);
        h << "</div></div>\n";
    }
    h << "</body></html>\n";
    return h.str();
}

}  // namespace oris::author
