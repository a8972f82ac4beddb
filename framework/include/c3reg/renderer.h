// Interface of a raycasting renderer. The mesh is set once (BVH built once); each render takes the camera pose
// in the model's frame, so a new model transform changes only the rays, never the acceleration structure.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "c3reg/component.h"
#include "c3reg/mesh.h"
#include "c3reg/ray_table.h"

namespace c3reg {

// Which buffers a render fills; the hot registration loop asks for depth only.
enum RenderOutputs : unsigned {
  kRenderDepth = 1u << 0,      // depth_mm
  kRenderPrimitive = 1u << 1,  // primitive_id
  kRenderNormals = 1u << 2,    // normals_camera
  kRenderShading = 1u << 3,    // shading (Lambertian, light at the camera)
  kRenderHitPoint = 1u << 4,   // hit_point_model
  kRenderAll = 0x1fu,
};

struct RenderResult {
  cv::Mat depth_mm;         // CV_32F, z-depth along the camera's z axis; 0 where no hit or inactive
  cv::Mat primitive_id;     // CV_32S, triangle index; -1 where no hit
  cv::Mat normals_camera;   // CV_32FC3, unit surface normal in the camera frame, facing the camera; 0 where no hit
  cv::Mat shading;          // CV_32F in [0, 1]: 0.1 + 0.9 |cos| between ray and normal (as C3VD); 0 where no hit
  cv::Mat hit_point_model;  // CV_32FC3, hit point in the model frame (mm)
};

class Renderer : public Component {
 public:
  static constexpr ComponentKind kKind = ComponentKind::Renderer;

  // Builds the acceleration structure. Called once before any render; the mesh must outlive the renderer.
  virtual void set_mesh(const Mesh& mesh) = 0;
  // Thread-safe: may be called concurrently (one call per candidate of a population). Parallelizes internally
  // over the image when called outside a parallel region.
  virtual void render(const RayTable& rays, const Eigen::Isometry3d& T_model_camera, unsigned outputs,
                      RenderResult* result) const = 0;

  // The occlusion frame (C3VD's): CV_8U, 255 where the pixel's surface hides another part of the mesh closer than
  // max_distance_mm to the camera origin, else 0 (also where no hit or inactive). "Hides" means the ray, past its
  // first hit, meets a surface facing the way the first one faces (a surface the camera would see were the first
  // removed); a surface facing the other way is the far side of the same sheet of tissue, such as the back of a fold,
  // and does not count on its own. Thread-safe as render(). The default says the renderer cannot do it.
  virtual void render_occlusion(const RayTable& rays, const Eigen::Isometry3d& T_model_camera,
                                double max_distance_mm, cv::Mat* occlusion) const;
};

}  // namespace c3reg
