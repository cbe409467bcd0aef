#pragma once
//! \file The validation report as one self-contained HTML page (`oris validate --report`): a
//! summary, an SVG bar chart of each entry's worst residual against the tolerance, and per entry
//! its front and profile renders (PNG data URIs), its dimension table and its contractions.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "author/validate.h"
#include "render/render.h"
#include "rig/rig_io.h"
#include "rig/vocab/base64.h"

namespace oris::author {

//! The page for `validation` of the library `library_name` on `face`; renders are
//! `width` x `height` pixels. The same inputs give the same bytes.
//! \throw std::runtime_error when no renderer can be made (see render::Renderer).
std::string validation_report_html(const Validation& validation,
                                   const std::string& library_name,
                                   const rig::RiggedFace& face,
                                   int width,
                                   int height);

//! Video frames shown beside an entry's renders (the mouth crops it was pooled from).
struct EntryFrames {
    std::vector<render::Image> images;
    std::vector<std::string> captions;  //!< one per image ("clip@frame")
};

//! The same page with, for the entries named in `frames`, their video frames beside the renders.
std::string validation_report_html(const Validation& validation,
                                   const std::string& library_name,
                                   const rig::RiggedFace& face,
                                   int width,
                                   int height,
                                   const std::map<std::string, EntryFrames>& frames);

//! Standard base64 (RFC 4648, with '=' padding): the vocabulary's (rig/vocab/base64.h).
using oris::base64;

}  // namespace oris::author
