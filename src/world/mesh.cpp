#include "world/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <map>
#include <mutex>

#include "core/error.h"

namespace fuselab {
namespace {

void append_node(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh& out, bool& any_color) {
  const aiMatrix4x4 M = parent * node->mTransformation;
  aiMatrix3x3 N(M);
  N.Inverse().Transpose();
  for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[mi]];
    Rgba color{0.7f, 0.7f, 0.7f, 1.0f};
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
      aiColor4D c;
      if (scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
        color = {c.r, c.g, c.b, c.a};
        any_color = true;
      }
    }
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = M * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
      aiVector3D n = mesh->HasNormals() ? N * mesh->mNormals[v] : aiVector3D(0, 0, 1);
      n.Normalize();
      out.normals.emplace_back(n.x, n.y, n.z);
      out.colors.push_back(color);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) append_node(scene, node->mChildren[c], M, out, any_color);
}

}  // namespace

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const TriangleMesh>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(path); it != cache.end()) return it->second;

  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "mesh file not found");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                aiProcess_PreTransformVertices * 0 | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string why = importer.GetErrorString();
    throw InputError(path, 0, "cannot read mesh: " + (why.empty() ? std::string("unknown format") : why));
  }
  auto mesh = std::make_shared<TriangleMesh>();
  bool any_color = false;
  append_node(scene, scene->mRootNode, aiMatrix4x4(), *mesh, any_color);
  mesh->has_material_color = any_color;
  if (mesh->indices.empty()) throw InputError(path, 0, "mesh has no triangles");
  cache[path] = mesh;
  return mesh;
}

}  // namespace fuselab
