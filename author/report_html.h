#pragma once
//! \file The validation report as one self-contained HTML page (`oris validate --report`): a
//! summary, an SVG bar chart of each entry's worst residual against the tolerance, and per entry
//! its front and profile renders (PNG data URIs), its dimension table and its contractions.

#include <cstdint>
#include <span>
#include <string>

#include "author/validate.h"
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

//! Standard base64 (RFC 4648, with '=' padding): the vocabulary's (rig/vocab/base64.h).
using oris::base64;

}  // namespace oris::author
