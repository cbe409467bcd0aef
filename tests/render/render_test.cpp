// Tests for the headless renderer. They render for real (EGL + Mesa); if no context can be
// created every test that renders fails, on purpose: rendering must work on every build machine.

#include "render/render.h"

#include <png.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "rig/vocab/errors.h"

namespace oris::render {
namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 120;

//! One renderer for the whole suite: creating contexts is the slow part. If construction throws,
//! the next call tries again, so every test reports the EGL failure itself.
Renderer& renderer() {
    static Renderer instance(kWidth, kHeight);
    return instance;
}

// ---- meshes ----------------------------------------------------------------------------------

//! Makes every triangle counter-clockwise seen from outside (away from `inside`) and drops
//! degenerate ones, so the generators below need not get their winding right by hand.
void orient_outward(RenderMesh& mesh, const glm::dvec3& inside) {
    std::vector<std::array<int, 3>> kept;
    for (auto t : mesh.triangles) {
        const glm::dvec3 a = mesh.positions[static_cast<std::size_t>(t[0])];
        const glm::dvec3 b = mesh.positions[static_cast<std::size_t>(t[1])];
        const glm::dvec3 c = mesh.positions[static_cast<std::size_t>(t[2])];
        const glm::dvec3 n = glm::cross(b - a, c - a);
        if (glm::length(n) < 1e-12) continue;
        if (glm::dot(n, (a + b + c) / 3.0 - inside) < 0.0) std::swap(t[1], t[2]);
        kept.push_back(t);
    }
    mesh.triangles = kept;
}

RenderMesh make_sphere(double radius, int stacks = 24, int slices = 32,
                       glm::dvec3 centre = glm::dvec3(0.0)) {
    RenderMesh mesh;
    const double pi = std::numbers::pi;
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j) {
            const double theta = pi * i / stacks, phi = 2.0 * pi * j / slices;
            mesh.positions.push_back(centre + radius * glm::dvec3(std::sin(theta) * std::sin(phi),
                                                                  std::cos(theta),
                                                                  std::sin(theta) * std::cos(phi)));
        }
    const auto id = [&](int i, int j) { return i * (slices + 1) + j; };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
            mesh.triangles.push_back({id(i, j + 1), id(i + 1, j), id(i + 1, j + 1)});
        }
    orient_outward(mesh, centre);
    return mesh;
}

//! Axis-aligned box from `lo` to `hi`, 8 corners and 12 triangles.
RenderMesh make_box(glm::dvec3 lo, glm::dvec3 hi) {
    RenderMesh mesh;
    for (int i = 0; i < 8; ++i)
        mesh.positions.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y,
                                  (i & 4) ? hi.z : lo.z});
    mesh.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                      {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 3, 7}, {1, 7, 5}};
    orient_outward(mesh, 0.5 * (lo + hi));
    return mesh;
}

//! A square in the plane z = `z`, facing +z, all of one region.
RenderMesh make_square(double half, double z, Region region) {
    RenderMesh mesh;
    mesh.positions = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    mesh.regions.assign(4, region);
    return mesh;
}

RenderMesh merge(const RenderMesh& a, const RenderMesh& b) {
    RenderMesh out = a;
    const int offset = static_cast<int>(a.positions.size());
    out.positions.insert(out.positions.end(), b.positions.begin(), b.positions.end());
    for (auto t : b.triangles)
        out.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    if (out.regions.empty()) out.regions.assign(a.positions.size(), Region::Skin);
    if (b.regions.empty())
        out.regions.insert(out.regions.end(), b.positions.size(), Region::Skin);
    else
        out.regions.insert(out.regions.end(), b.regions.begin(), b.regions.end());
    return out;
}

// ---- pixels ----------------------------------------------------------------------------------

struct Rgb {
    int r, g, b;
    double luminance() const { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }
};

Rgb pixel(const Image& image, int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                           static_cast<std::size_t>(x)) * 3;
    return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

Rgb background_rgb(const RenderOptions& options = {}) {
    const auto to8 = [](float v) { return static_cast<int>(std::lround(v * 255.0f)); };
    return {to8(options.background.r), to8(options.background.g), to8(options.background.b)};
}

bool is_background(const Rgb& p, const Rgb& bg = background_rgb()) {
    return std::abs(p.r - bg.r) <= 2 && std::abs(p.g - bg.g) <= 2 && std::abs(p.b - bg.b) <= 2;
}

int count_foreground(const Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) n += is_background(pixel(image, x, y)) ? 0 : 1;
    return n;
}

double mean_foreground_luminance(const Image& image) {
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const Rgb p = pixel(image, x, y);
            if (is_background(p)) continue;
            sum += p.luminance();
            ++n;
        }
    return n > 0 ? sum / n : 0.0;
}

bool is_reddish(const Rgb& p) { return p.r > 100 && p.r > 2 * p.g && p.r > 2 * p.b; }

//! Mean x of pixels satisfying `pred`, or -1 if none.
double mean_x_where(const Image& image, const std::function<bool(const Rgb&)>& pred) {
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (pred(pixel(image, x, y))) {
                sum += x;
                ++n;
            }
    return n > 0 ? sum / n : -1.0;
}

RenderOptions view_options(View view) {
    RenderOptions options;
    options.view = view;
    return options;
}

// ---- parse_view ------------------------------------------------------------------------------

TEST(ParseView, AcceptsTheDocumentedNames) {
    EXPECT_EQ(parse_view("front"), View::Front);
    EXPECT_EQ(parse_view("profile"), View::Profile);
    EXPECT_EQ(parse_view("three-quarter"), View::ThreeQuarter);
    EXPECT_EQ(parse_view("three_quarter"), View::ThreeQuarter);
}

TEST(ParseView, RejectsOtherNamesNamingValueAndChoices) {
    try {
        parse_view("side");
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("side"), std::string::npos) << message;
        EXPECT_NE(message.find("front"), std::string::npos) << message;
        EXPECT_NE(message.find("three-quarter"), std::string::npos) << message;
    }
    EXPECT_THROW(parse_view("Front"), InvalidInput);
    EXPECT_THROW(parse_view(""), InvalidInput);
}

// ---- basic frames ----------------------------------------------------------------------------

TEST(Render, ImageIsWidthTimesHeightTimesThree) {
    const Image image = renderer().render(make_sphere(10.0), {});
    EXPECT_EQ(image.width, kWidth);
    EXPECT_EQ(image.height, kHeight);
    EXPECT_EQ(image.rgb.size(), static_cast<std::size_t>(kWidth) * kHeight * 3);
    EXPECT_EQ(renderer().width(), kWidth);
    EXPECT_EQ(renderer().height(), kHeight);
}

TEST(Render, NonSquareRendererHasItsOwnSize) {
    Renderer wide(200, 50);
    const Image image = wide.render(make_sphere(10.0), {});
    EXPECT_EQ(image.width, 200);
    EXPECT_EQ(image.height, 50);
    EXPECT_EQ(image.rgb.size(), 200u * 50u * 3u);
    // The sphere fits the short side: the middle column is covered, the far left is not.
    EXPECT_FALSE(is_background(pixel(image, 100, 25)));
    EXPECT_TRUE(is_background(pixel(image, 5, 25)));
}

TEST(Render, EmptyMeshRendersBackgroundOnly) {
    RenderOptions options;
    options.background = {0.5f, 0.25f, 0.75f};
    const Image image = renderer().render(RenderMesh{}, options);
    ASSERT_EQ(image.rgb.size(), static_cast<std::size_t>(kWidth) * kHeight * 3);
    const Rgb bg = background_rgb(options);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) ASSERT_TRUE(is_background(pixel(image, x, y), bg));
}

TEST(Render, SphereFrontCoversCentreNotCorners) {
    const Image image = renderer().render(make_sphere(10.0), view_options(View::Front));
    EXPECT_FALSE(is_background(pixel(image, kWidth / 2, kHeight / 2)));
    const std::initializer_list<std::pair<int, int>> corners = {
        {0, 0}, {kWidth - 1, 0}, {0, kHeight - 1}, {kWidth - 1, kHeight - 1}};
    for (auto [x, y] : corners)
        EXPECT_TRUE(is_background(pixel(image, x, y))) << x << "," << y;
}

TEST(Render, CubeFrontCoversCentreNotCorners) {
    const Image image =
        renderer().render(make_box(glm::dvec3(-0.5), glm::dvec3(0.5)), view_options(View::Front));
    EXPECT_FALSE(is_background(pixel(image, kWidth / 2, kHeight / 2)));
    EXPECT_TRUE(is_background(pixel(image, 0, 0)));
    EXPECT_TRUE(is_background(pixel(image, kWidth - 1, kHeight - 1)));
}

TEST(Render, BoundingSphereFillsMostOfTheHeight) {
    // radius <= 0 frames the mesh's bounding sphere with a thin margin.
    const Image image = renderer().render(make_sphere(10.0, 48, 64), {});
    EXPECT_FALSE(is_background(pixel(image, kWidth / 2, kHeight / 10)));
    EXPECT_FALSE(is_background(pixel(image, kWidth / 2, kHeight * 9 / 10)));
    EXPECT_TRUE(is_background(pixel(image, kWidth / 2, 0)));
    EXPECT_TRUE(is_background(pixel(image, kWidth / 2, kHeight - 1)));
}

TEST(Render, TargetAndRadiusZoomIn) {
    // Framing a 1 mm sphere at the front pole of a 10 mm sphere fills the whole image with skin.
    RenderOptions options;
    options.target = {0.0, 0.0, 10.0};
    options.radius = 1.0;
    const Image image = renderer().render(make_sphere(10.0), options);
    EXPECT_EQ(count_foreground(image), kWidth * kHeight);
}

TEST(Render, MeshOffTheOriginIsFramed) {
    const Image image =
        renderer().render(make_sphere(5.0, 24, 32, glm::dvec3(100.0, -40.0, 25.0)), {});
    EXPECT_FALSE(is_background(pixel(image, kWidth / 2, kHeight / 2)));
    EXPECT_TRUE(is_background(pixel(image, 0, 0)));
}

// ---- shading and regions ---------------------------------------------------------------------

TEST(Render, SkinIsSkinColoured) {
    const Rgb p = pixel(renderer().render(make_sphere(10.0), {}), kWidth / 2, kHeight / 2);
    EXPECT_GT(p.r, p.g);
    EXPECT_GT(p.g, p.b);
    EXPECT_GT(p.luminance(), 100.0);
}

TEST(Render, InteriorIsDarkerThanSkin) {
    RenderMesh mesh = make_sphere(10.0);
    const double skin = mean_foreground_luminance(renderer().render(mesh, {}));
    mesh.regions.assign(mesh.positions.size(), Region::Interior);
    const double interior = mean_foreground_luminance(renderer().render(mesh, {}));
    EXPECT_GT(interior, 0.0);  // still drawn, not background
    EXPECT_LT(interior, 0.4 * skin) << "skin " << skin << " interior " << interior;
}

TEST(Render, LipIsRedAndEyeIsOffWhite) {
    RenderMesh mesh = make_sphere(10.0);
    mesh.regions.assign(mesh.positions.size(), Region::Lip);
    const Rgb lip = pixel(renderer().render(mesh, {}), kWidth / 2, kHeight / 2);
    EXPECT_TRUE(is_reddish(lip)) << lip.r << " " << lip.g << " " << lip.b;

    mesh.regions.assign(mesh.positions.size(), Region::Eye);
    const Rgb eye = pixel(renderer().render(mesh, {}), kWidth / 2, kHeight / 2);
    EXPECT_GT(eye.luminance(), 180.0);
    EXPECT_LT(std::max({eye.r, eye.g, eye.b}) - std::min({eye.r, eye.g, eye.b}), 25);
}

TEST(Render, RegionColoursFollowTheVertices) {
    // Lower half lip, upper half skin: the lower part of the image is red, the upper is not.
    RenderMesh mesh = make_sphere(10.0, 32, 32);
    for (const glm::dvec3& p : mesh.positions)
        mesh.regions.push_back(p.y < 0.0 ? Region::Lip : Region::Skin);
    const Image image = renderer().render(mesh, {});
    EXPECT_TRUE(is_reddish(pixel(image, kWidth / 2, kHeight * 3 / 4)));
    EXPECT_FALSE(is_reddish(pixel(image, kWidth / 2, kHeight / 4)));
}

TEST(Render, LambertShadingVariesAcrossTheSphere) {
    // The key light sits up and to the left of the camera: upper left bright, lower right dim.
    const Image image = renderer().render(make_sphere(10.0, 48, 64), {});
    const double upper_left = pixel(image, kWidth / 2 - 18, kHeight / 2 - 18).luminance();
    const double lower_right = pixel(image, kWidth / 2 + 30, kHeight / 2 + 30).luminance();
    EXPECT_GT(upper_left, lower_right + 40.0) << upper_left << " vs " << lower_right;
}

TEST(Render, InsideSurfacesAreLitTwoSided) {
    // A hemispherical bowl opening toward the camera: we see its inside, whose outward normals
    // point away from us. Two-sided lighting lights it like a front face.
    RenderMesh bowl = make_sphere(10.0, 24, 32);
    RenderMesh kept;
    kept.positions = bowl.positions;
    for (auto t : bowl.triangles) {
        const double z = (bowl.positions[static_cast<std::size_t>(t[0])].z +
                          bowl.positions[static_cast<std::size_t>(t[1])].z +
                          bowl.positions[static_cast<std::size_t>(t[2])].z) / 3.0;
        if (z < 0.0) kept.triangles.push_back(t);
    }
    const Rgb inside = pixel(renderer().render(kept, {}), kWidth / 2, kHeight / 2);
    const Rgb outside = pixel(renderer().render(bowl, {}), kWidth / 2, kHeight / 2);
    EXPECT_GT(inside.luminance(), 0.8 * outside.luminance())
        << inside.luminance() << " vs " << outside.luminance();
}

TEST(Render, DepthTestHidesTheFartherSurfaceWhateverTheOrder) {
    const RenderMesh near_skin = make_square(5.0, 2.0, Region::Skin);
    const RenderMesh far_eye = make_square(8.0, -2.0, Region::Eye);
    RenderOptions options;
    options.radius = 10.0;
    const auto centre = [&](const RenderMesh& mesh) {
        return pixel(renderer().render(mesh, options), kWidth / 2, kHeight / 2);
    };
    const Rgb a = centre(merge(near_skin, far_eye));
    const Rgb b = centre(merge(far_eye, near_skin));
    EXPECT_EQ(a.r, b.r);
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.b, b.b);
    EXPECT_GT(a.r - a.b, 40) << "centre should be the near skin square, not the far eye square";
}

TEST(Render, NormalsAreRecomputedFromPositions) {
    // Same topology, different positions: the sphere squashed flat in z faces the camera
    // everywhere, so its rim is lit much more than the round sphere's rim.
    const RenderMesh round = make_sphere(10.0, 48, 64);
    RenderMesh flat = round;
    for (glm::dvec3& p : flat.positions) p.z *= 0.05;
    RenderOptions options;
    options.radius = 11.0;
    const int x = kWidth / 2 + 38, y = kHeight / 2;  // near the right rim
    const double round_rim = pixel(renderer().render(round, options), x, y).luminance();
    const double flat_rim = pixel(renderer().render(flat, options), x, y).luminance();
    EXPECT_GT(flat_rim, round_rim + 30.0) << flat_rim << " vs " << round_rim;
}

TEST(Render, RepeatedAndInterleavedMeshesGiveIdenticalFrames) {
    // Buffers are reused between calls; changing topology and back must not leave stale data.
    const RenderMesh sphere = make_sphere(10.0);
    RenderMesh lips = make_sphere(10.0, 12, 16);
    lips.regions.assign(lips.positions.size(), Region::Lip);
    const Image first = renderer().render(sphere, {});
    const Image other = renderer().render(lips, {});
    const Image cube = renderer().render(make_box(glm::dvec3(-1.0), glm::dvec3(1.0)), {});
    const Image again = renderer().render(sphere, {});
    EXPECT_EQ(first.rgb, again.rgb);
    EXPECT_NE(first.rgb, other.rgb);
    EXPECT_NE(first.rgb, cube.rgb);
}

TEST(Render, TwoRenderersCanBeUsedAlternately) {
    Renderer a(64, 48), b(96, 72);
    const RenderMesh sphere = make_sphere(10.0);
    const Image a1 = a.render(sphere, {});
    const Image b1 = b.render(sphere, {});
    const Image a2 = a.render(sphere, {});
    EXPECT_EQ(a1.rgb.size(), 64u * 48u * 3u);
    EXPECT_EQ(b1.rgb.size(), 96u * 72u * 3u);
    EXPECT_EQ(a1.rgb, a2.rgb);
    // The shared suite renderer still works after these were made and destroyed.
    EXPECT_FALSE(is_background(pixel(renderer().render(sphere, {}), kWidth / 2, kHeight / 2)));
}

TEST(Render, RenderersCanBeCreatedAgainAfterAllAreGone) {
    for (int i = 0; i < 3; ++i) {
        Renderer r(32, 32);
        EXPECT_FALSE(is_background(pixel(r.render(make_sphere(1.0), {}), 16, 16)));
    }
}

TEST(Render, RendererBuiltOnOneThreadRendersOnAnother) {
    Renderer r(48, 32);
    Image image;
    std::thread worker([&] { image = r.render(make_sphere(1.0), {}); });
    worker.join();
    ASSERT_EQ(image.rgb.size(), 48u * 32u * 3u);
    EXPECT_FALSE(is_background(pixel(image, 24, 16)));
    // The worker has exited; the renderer is usable here again, with the same result.
    EXPECT_EQ(r.render(make_sphere(1.0), {}).rgb, image.rgb);
    std::thread second([&] { image = r.render(make_sphere(1.0), {}); });
    second.join();
    EXPECT_FALSE(is_background(pixel(image, 24, 16)));
}

// ---- views -----------------------------------------------------------------------------------

//! A ball with a long "nose" box along +z whose tip is lip-coloured: asymmetric in every view.
RenderMesh make_head_with_nose() {
    RenderMesh head = make_sphere(10.0);
    RenderMesh nose = make_box({-1.5, -1.5, 5.0}, {1.5, 1.5, 18.0});
    nose.regions.assign(nose.positions.size(), Region::Skin);
    for (std::size_t i = 0; i < nose.positions.size(); ++i)
        if (nose.positions[i].z > 10.0) nose.regions[i] = Region::Lip;
    return merge(head, nose);
}

TEST(Render, ProfileDiffersFromFront) {
    const RenderMesh mesh = make_head_with_nose();
    const Image front = renderer().render(mesh, view_options(View::Front));
    const Image profile = renderer().render(mesh, view_options(View::Profile));
    const Image three = renderer().render(mesh, view_options(View::ThreeQuarter));
    EXPECT_NE(front.rgb, profile.rgb);
    EXPECT_NE(front.rgb, three.rgb);
    EXPECT_NE(profile.rgb, three.rgb);
    // Seen from the front the nose is a square at the centre; from the side it sticks out.
    int differing = 0;
    for (std::size_t i = 0; i < front.rgb.size(); i += 3)
        differing += (std::abs(front.rgb[i] - profile.rgb[i]) > 20) ? 1 : 0;
    EXPECT_GT(differing, kWidth * kHeight / 20);
}

TEST(Render, ProfileShowsTheSubjectsRightWithTheFaceToTheImageRight) {
    const RenderMesh mesh = make_head_with_nose();
    const auto red_x = [&](View view) {
        return mean_x_where(renderer().render(mesh, view_options(view)), is_reddish);
    };
    const double front_x = red_x(View::Front);
    const double profile_x = red_x(View::Profile);
    const double three_x = red_x(View::ThreeQuarter);
    ASSERT_GE(front_x, 0.0);
    ASSERT_GE(profile_x, 0.0);
    ASSERT_GE(three_x, 0.0);
    EXPECT_NEAR(front_x, kWidth / 2.0, 4.0);
    EXPECT_GT(profile_x, kWidth * 0.7);
    EXPECT_GT(three_x, kWidth * 0.55);
    EXPECT_LT(three_x, profile_x);
}

TEST(Render, ThreeQuarterLooksSlightlyFromAbove) {
    // A marker on top of the head shows in the three-quarter view but not in the level front view.
    RenderMesh mesh = make_sphere(10.0, 32, 32);
    for (const glm::dvec3& p : mesh.positions)
        mesh.regions.push_back(p.y > 9.0 ? Region::Lip : Region::Skin);
    RenderOptions options;
    options.radius = 12.0;
    const auto count_red = [](const Image& image) {
        int n = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) n += is_reddish(pixel(image, x, y)) ? 1 : 0;
        return n;
    };
    options.view = View::Front;
    const int front = count_red(renderer().render(mesh, options));
    options.view = View::ThreeQuarter;
    const int three = count_red(renderer().render(mesh, options));
    EXPECT_GT(three, front + 20) << three << " vs " << front;
}

// ---- segments --------------------------------------------------------------------------------

bool is_green(const Rgb& p) { return p.g > 180 && p.r < 90 && p.b < 90; }

TEST(Render, SegmentIsDrawnOverTheMeshWhereItProjects) {
    // A horizontal segment through the middle of (inside) the sphere: no depth test, so visible.
    RenderOptions options;
    options.radius = 10.0;
    options.segments.push_back({{-5.0, 0.0, 0.0}, {5.0, 0.0, 0.0}, {0.0f, 1.0f, 0.0f}});
    const Image image = renderer().render(make_sphere(10.0), options);
    EXPECT_TRUE(is_green(pixel(image, kWidth / 2, kHeight / 2)));
    EXPECT_TRUE(is_green(pixel(image, kWidth / 2 - 10, kHeight / 2)));
    EXPECT_TRUE(is_green(pixel(image, kWidth / 2 + 10, kHeight / 2)));
    EXPECT_FALSE(is_green(pixel(image, kWidth / 2, kHeight / 2 - 10)));  // only ~3 px thick
    EXPECT_FALSE(is_green(pixel(image, kWidth / 2, kHeight / 2 + 10)));
    EXPECT_FALSE(is_green(pixel(image, 2, kHeight / 2)));  // beyond its end
    // Without the segment there is no green at all.
    options.segments.clear();
    EXPECT_FALSE(is_green(pixel(renderer().render(make_sphere(10.0), options), kWidth / 2,
                                kHeight / 2)));
}

TEST(Render, SegmentEndsHaveDotsAndTheInsertionDotIsLarger) {
    RenderOptions options;
    options.radius = 10.0;
    options.segments.push_back({{-6.0, 0.0, 0.0}, {6.0, 0.0, 0.0}, {0.0f, 1.0f, 0.0f}});
    const Image image = renderer().render(RenderMesh{}, options);
    // Column profile: green height at each x. The line is ~3 px; dots are wider.
    const auto green_height = [&](int x) {
        int n = 0;
        for (int y = 0; y < kHeight; ++y) n += is_green(pixel(image, x, y)) ? 1 : 0;
        return n;
    };
    int left = -1, right = -1;
    for (int x = 0; x < kWidth; ++x)
        if (green_height(x) > 0) {
            if (left < 0) left = x;
            right = x;
        }
    ASSERT_GE(left, 0) << "segment not drawn";
    const int mid = green_height((left + right) / 2);
    int attachment = 0, insertion = 0;
    for (int x = left; x < left + 8; ++x) attachment = std::max(attachment, green_height(x));
    for (int x = right - 8; x <= right; ++x) insertion = std::max(insertion, green_height(x));
    EXPECT_GE(mid, 2);
    EXPECT_LE(mid, 4);
    EXPECT_GT(attachment, mid);
    EXPECT_GT(insertion, attachment);
}

TEST(Render, SegmentBetweenTheCameraAndTheMeshIsStillDrawn) {
    // Closer to the eye than any mesh point, so in front of the mesh's depth range.
    RenderOptions options;
    options.segments.push_back({{-0.3, 0.0, 2.5}, {0.3, 0.0, 2.5}, {0.0f, 1.0f, 0.0f}});
    const Image image = renderer().render(make_sphere(1.0), options);
    EXPECT_TRUE(is_green(pixel(image, kWidth / 2, kHeight / 2)));
}

TEST(Render, SegmentReachingBehindTheCameraIsClipped) {
    // One end far behind the camera: the visible part still draws, ending in a dot at the origin.
    RenderOptions options;
    options.radius = 10.0;
    options.segments.push_back({{0.0, 0.0, 5000.0}, {0.0, 0.0, 0.0}, {0.0f, 1.0f, 0.0f}});
    const Image image = renderer().render(RenderMesh{}, options);
    EXPECT_TRUE(is_green(pixel(image, kWidth / 2, kHeight / 2)));
}

// ---- validation ------------------------------------------------------------------------------

TEST(Render, TriangleIndexOutOfRangeThrowsNamingIt) {
    RenderMesh mesh = make_sphere(1.0, 4, 4);
    mesh.triangles[3][1] = static_cast<int>(mesh.positions.size());
    try {
        renderer().render(mesh, {});
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("triangles[3][1]"), std::string::npos) << e.what();
    }
    mesh.triangles[3][1] = -1;
    EXPECT_THROW(renderer().render(mesh, {}), InvalidInput);
}

TEST(Render, TrianglesWithoutPositionsThrow) {
    RenderMesh mesh;
    mesh.triangles = {{0, 1, 2}};
    EXPECT_THROW(renderer().render(mesh, {}), InvalidInput);
}

TEST(Render, RegionsSizeMismatchThrowsNamingTheField) {
    RenderMesh mesh = make_sphere(1.0, 4, 4);
    mesh.regions.assign(mesh.positions.size() - 1, Region::Skin);
    try {
        renderer().render(mesh, {});
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("regions"), std::string::npos) << e.what();
    }
}

TEST(Render, NonFinitePositionThrows) {
    RenderMesh mesh = make_sphere(1.0, 4, 4);
    mesh.positions[2].y = std::nan("");
    EXPECT_THROW(renderer().render(mesh, {}), InvalidInput);
}

TEST(Render, StillWorksAfterRejectedInput) {
    RenderMesh bad = make_sphere(1.0, 4, 4);
    bad.triangles[0][0] = 1000;
    EXPECT_THROW(renderer().render(bad, {}), InvalidInput);
    const Image image = renderer().render(make_sphere(1.0), {});
    EXPECT_FALSE(is_background(pixel(image, kWidth / 2, kHeight / 2)));
}

TEST(Renderer, RejectsNonPositiveSize) {
    EXPECT_THROW(Renderer(0, 10), InvalidInput);
    EXPECT_THROW(Renderer(10, -1), InvalidInput);
}

// ---- PNG -------------------------------------------------------------------------------------

class PngTest : public ::testing::Test {
protected:
    void SetUp() override {
        // Per process and per test, so parallel ctest runs do not share a directory.
        dir_ = std::filesystem::temp_directory_path() /
               ("oris_render_test_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::filesystem::path dir_;
};

//! Reads an 8-bit RGB PNG with libpng, independently of write_png.
Image read_png(const std::filesystem::path& path) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_file(&png, path.c_str()) == 0)
        throw std::runtime_error("read_png: " + std::string(png.message));
    png.format = PNG_FORMAT_RGB;
    Image image;
    image.width = static_cast<int>(png.width);
    image.height = static_cast<int>(png.height);
    image.rgb.resize(PNG_IMAGE_SIZE(png));
    if (png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr) == 0)
        throw std::runtime_error("read_png: " + std::string(png.message));
    return image;
}

TEST_F(PngTest, RoundTripKeepsEveryPixel) {
    RenderOptions options;
    options.segments.push_back({{-5.0, 2.0, 0.0}, {5.0, -3.0, 4.0}, {0.1f, 0.9f, 0.3f}});
    const Image image = renderer().render(make_head_with_nose(), options);
    const auto path = dir_ / "frame.png";
    write_png(path, image);
    const Image back = read_png(path);
    EXPECT_EQ(back.width, image.width);
    EXPECT_EQ(back.height, image.height);
    EXPECT_EQ(back.rgb, image.rgb);
    // Nothing but the target is left behind.
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_)) ++files;
    EXPECT_EQ(files, 1);
}

TEST_F(PngTest, HandWrittenImageRoundTripsExactly) {
    Image image;
    image.width = 3;
    image.height = 2;
    image.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 1, 2, 3, 128, 128, 128, 250, 251, 252};
    const auto path = dir_ / "tiny.png";
    write_png(path, image);
    const Image back = read_png(path);
    EXPECT_EQ(back.width, 3);
    EXPECT_EQ(back.height, 2);
    EXPECT_EQ(back.rgb, image.rgb);  // rows top to bottom, as in Image
}

TEST_F(PngTest, OverwritesAnExistingFile) {
    const auto path = dir_ / "again.png";
    { std::ofstream(path) << "old content"; }
    Image image{1, 1, {10, 20, 30}};
    write_png(path, image);
    EXPECT_EQ(read_png(path).rgb, image.rgb);
}

TEST_F(PngTest, UnwritableDirectoryThrowsIoErrorNamingThePath) {
    const auto path = dir_ / "missing" / "frame.png";
    const Image image{2, 2, std::vector<std::uint8_t>(12, 100)};
    try {
        write_png(path, image);
        FAIL() << "expected IoError";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(PngTest, MalformedImageThrowsAndWritesNothing) {
    const auto path = dir_ / "bad.png";
    const Image image{4, 4, std::vector<std::uint8_t>(10, 0)};
    EXPECT_THROW(write_png(path, image), InvalidInput);
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_THROW(write_png(path, Image{}), InvalidInput);
}

}  // namespace
}  // namespace oris::render
