// Hits that are not there: the back faces of single-sided surfaces, for camera rays, and the
// cut-outs of masked surfaces (by their alpha factor and their base colour texture's alpha),
// for closest-hit and occlusion rays, single and in packets.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "render/gltf_scene.h"
#include "render/ray_tracer.h"
#include "samplers/hash.h"
#include "support/gltf_builder.h"

namespace pmj {
namespace {

constexpr float inf = std::numeric_limits<float>::infinity();

// A quad in z = 0 over [-1, 1]^2, its front face toward +z (counter-clockwise seen from
// there), u running with x; behind it at z = -1, an opaque double-sided wall.
Scene quad_before_wall(const Material& quad_material) {
  Scene scene;
  Material wall;
  scene.materials = {quad_material, wall};
  Mesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  quad.uvs = {{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
  Mesh back = quad;
  for (glm::vec3& p : back.positions) p.z = -1;
  back.material = 1;
  back.uvs.clear();
  scene.meshes = {quad, back};
  return scene;
}

// Where a ray down the z axis toward -z at (x, y) stops: 0 on the quad, 1 on the wall, and
// whether the ray from z = 2 to z = -0.5 is occluded; single and in a packet of one.
struct Seen {
  uint32_t mesh;
  bool blocked;
};
Seen seen_at(const RayTracer& tracer, float x, float y, float z = 2, float dz = -1) {
  const glm::vec3 origin(x, y, z), direction(0, 0, dz);
  Hit hit;
  const bool found = tracer.intersect(origin, direction, hit);
  const float to_middle = std::abs(z - (dz < 0 ? -0.5f : 0.5f));
  const bool blocked = tracer.occluded(origin, direction, to_middle);
  const std::vector<Ray> rays = {{origin, direction, inf, 0.0f}};
  std::vector<Hit> hits(1);
  tracer.intersect(rays, hits);
  const std::vector<Ray> shadow = {{origin, direction, to_middle, 0.0f}};
  std::vector<uint8_t> packet_blocked(1);
  tracer.occluded(shadow, packet_blocked);
  EXPECT_EQ(hits[0].found(), found);
  if (found) {
    EXPECT_EQ(hits[0].mesh, hit.mesh);
  }
  EXPECT_EQ(bool(packet_blocked[0]), blocked);
  return {found ? hit.mesh : Hit::no_hit, blocked};
}

// The mesh a camera ray (in a packet of its own) hits first, or Hit::no_hit.
uint32_t camera_sees(const RayTracer& tracer, glm::vec3 origin, glm::vec3 direction) {
  const std::vector<Ray> rays = {{origin, direction, inf, 0.0f, true}};
  std::vector<Hit> hits(1);
  tracer.intersect(rays, hits);
  return hits[0].mesh;
}

// The camera sees a single-sided surface from the front only; every other ray meets both its
// faces, and occlusion rays are stopped by both.
TEST(HitFilters, CamerasSeeSingleSidedSurfacesFromTheFrontOnly) {
  Material single;
  single.double_sided = false;
  const Scene scene = quad_before_wall(single);
  const RayTracer tracer(scene);
  const glm::vec3 down(0, 0, -1), up(0, 0, 1);
  EXPECT_EQ(camera_sees(tracer, {0.3f, 0.2f, 2}, down), 0u);
  EXPECT_EQ(camera_sees(tracer, {0.3f, 0.2f, -0.5f}, up), Hit::no_hit);  // through its back
  const Seen front = seen_at(tracer, 0.3f, 0.2f);
  EXPECT_EQ(front.mesh, 0u);
  EXPECT_TRUE(front.blocked);
  const Seen back = seen_at(tracer, 0.3f, 0.2f, -0.5f, 1);
  EXPECT_EQ(back.mesh, 0u);
  EXPECT_TRUE(back.blocked);

  const Scene both = quad_before_wall(Material{});
  const RayTracer both_tracer(both);
  EXPECT_EQ(camera_sees(both_tracer, {0.3f, 0.2f, -0.5f}, up), 0u);
}

TEST(HitFilters, AlphaBelowTheCutoffIsCutOut) {
  for (const float alpha : {0.3f, 0.6f}) {
    Material masked;
    masked.masked = true;
    masked.alpha = alpha;
    const Scene scene = quad_before_wall(masked);
    const RayTracer tracer(scene);
    const Seen seen = seen_at(tracer, 0.3f, 0.2f);
    EXPECT_EQ(seen.mesh, alpha < 0.5f ? 1u : 0u) << alpha;
    EXPECT_EQ(seen.blocked, alpha >= 0.5f) << alpha;
  }
}

// A 2x1 texture, alpha 0 then 1, clamped: bilinear alpha is (u - 1/4) / (1/2) between the
// texel centres, so it reaches the cutoff 0.5 at u = 0.5 (x = 0), and only the quad's right
// half is there; a transformed slot (u' = 1 - u) keeps the left half instead.
TEST(HitFilters, TextureAlphaCutsOutWhereItIsBelowTheCutoff) {
  for (const bool mirrored : {false, true}) {
    Material masked;
    masked.masked = true;
    masked.albedo_texture.texture = 0;
    if (mirrored) {
      masked.albedo_texture.transformed = true;
      masked.albedo_texture.transform = glm::mat3(glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(1, 0, 1));
    }
    Scene scene = quad_before_wall(masked);
    Texture texture;
    texture.width = 2, texture.height = 1;
    texture.texels = {glm::vec3(1.0f), glm::vec3(1.0f)};
    texture.alpha = {0.0f, 1.0f};
    texture.wrap_s = texture.wrap_t = Wrap::clamp;
    scene.textures = {texture};
    const RayTracer tracer(scene);
    for (const float x : {-0.9f, -0.1f, -0.02f, 0.02f, 0.1f, 0.9f}) {
      const bool there = mirrored ? x < 0 : x > 0;
      EXPECT_EQ(seen_at(tracer, x, 0.4f).mesh, there ? 0u : 1u) << x << (mirrored ? " mirrored" : "");
    }
  }
}

// Vertex colours' alpha multiplies too: 0 on the quad's left edge, 1 on its right, it reaches
// 0.5 at x = 0.
TEST(HitFilters, VertexAlphaCutsOutToo) {
  Material masked;
  masked.masked = true;
  Scene scene = quad_before_wall(masked);
  scene.meshes[0].colours = {{1, 1, 1, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 0}};
  const RayTracer tracer(scene);
  for (const float x : {-0.5f, -0.05f, 0.05f, 0.5f}) EXPECT_EQ(seen_at(tracer, x, 0.3f).mesh, x > 0 ? 0u : 1u) << x;
}

// Packets of random rays through a stack of single-sided and masked quads find what single
// rays find, lane by lane.
TEST(HitFilters, PacketsFindWhatSingleRaysFind) {
  Material single, masked;
  single.double_sided = false;
  masked.masked = true;
  masked.albedo_texture.texture = 0;
  Scene scene = quad_before_wall(single);
  Mesh cut = scene.meshes[0];
  for (glm::vec3& p : cut.positions) p.z = 0.5f, p.x *= 0.7f;
  cut.material = 2;
  scene.meshes.push_back(cut);
  scene.materials.push_back(masked);
  Texture texture;
  texture.width = texture.height = 4;
  texture.texels.assign(16, glm::vec3(1.0f));
  for (int i = 0; i < 16; ++i) texture.alpha.push_back((i * 7) % 3 ? 1.0f : 0.0f);
  scene.textures = {texture};
  const RayTracer tracer(scene);
  SplitMix64 rng(5);
  auto uniform = [&] { return float(double(rng.next() >> 11) * 0x1p-53); };
  std::vector<Ray> rays;
  for (int k = 0; k < 1000; ++k) {
    const glm::vec3 origin(2 * uniform() - 1, 2 * uniform() - 1, k % 2 ? 2.0f : -2.0f);
    const glm::vec3 target(2 * uniform() - 1, 2 * uniform() - 1, 0.25f);
    rays.push_back({origin, glm::normalize(target - origin), k % 3 ? inf : 3.0f, 0.0f});
  }
  std::vector<Hit> hits(rays.size());
  std::vector<uint8_t> blocked(rays.size());
  tracer.intersect(rays, hits);
  tracer.occluded(rays, blocked);
  int cut_out = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    Hit single_hit;
    const bool found = tracer.intersect(rays[k].origin, rays[k].direction, single_hit, rays[k].t_max);
    ASSERT_EQ(hits[k].found(), found) << k;
    if (found) {
      EXPECT_EQ(hits[k].mesh, single_hit.mesh) << k;
      EXPECT_EQ(hits[k].t, single_hit.t) << k;
    }
    EXPECT_EQ(bool(blocked[k]), tracer.occluded(rays[k].origin, rays[k].direction, rays[k].t_max)) << k;
    const glm::vec3 at_cut = rays[k].origin + rays[k].direction * ((0.5f - rays[k].origin.z) / rays[k].direction.z);
    if (rays[k].origin.z > 0 && std::abs(at_cut.x) < 0.7f && std::abs(at_cut.y) < 1 && found && single_hit.mesh != 2)
      ++cut_out;
  }
  EXPECT_GT(cut_out, 50);  // the rays do pass through cut-outs
}

// Through the loader: a mirrored node turns the front face (glTF's winding follows the
// determinant of the node's transform), and a single-sided quad stays seen from its front.
// (The light above faces the quad, so that the scene loads.)
TEST(HitFilters, MirroredNodesKeepTheirFrontFaces) {
  test::TemporaryDirectory dir("hit-filters");
  test::TestMesh quad{{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {0, 1, 2, 0, 2, 3}, 0, {}};
  test::TestMesh light{{{-1, -1, 5}, {1, -1, 5}, {1, 1, 5}, {-1, 1, 5}}, {0, 2, 1, 0, 3, 2}, 1, {}};
  test::TestCamera camera;
  std::string json = test::gltf_json({quad, light}, {{glm::vec3(0.5f), glm::vec3(0)}, {glm::vec3(0), glm::vec3(1)}},
                                     &camera);
  json.replace(json.find(R"("doubleSided":true,)"), 19, "");
  for (const bool mirror : {false, true}) {
    std::string text = json;
    if (mirror) text.replace(text.find(R"("mesh":0})"), 9, R"("mesh":0,"scale":[1,1,-1]})");
    std::vector<std::string> warnings;
    const Scene scene = load_gltf_scene(dir.file("quad.gltf", text), {}, warnings);
    ASSERT_FALSE(scene.materials[scene.meshes[0].material].double_sided);
    const RayTracer tracer(scene);
    const bool above = camera_sees(tracer, {0.2f, 0.1f, 2}, {0, 0, -1}) == 0;
    const bool below = camera_sees(tracer, {0.2f, 0.1f, -2}, {0, 0, 1}) == 0;
    EXPECT_EQ(above, !mirror) << (mirror ? "mirrored" : "as written");
    EXPECT_EQ(below, mirror) << (mirror ? "mirrored" : "as written");
  }
}

}  // namespace
}  // namespace pmj
