// om_mesh.hh - the OpenMesh types of the mesh layer (C++ only).
#ifndef SGI_OM_MESH_HH
#define SGI_OM_MESH_HH

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace sgi_om {

// double coordinates; status bits, which the importer uses to mark the
// faces it could only attach by duplicating vertices, and the decimater
// to mark what it deleted
struct Traits : public OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    VertexAttributes(OpenMesh::Attributes::Status);
    FaceAttributes(OpenMesh::Attributes::Status);
    EdgeAttributes(OpenMesh::Attributes::Status);
};
typedef OpenMesh::PolyMesh_ArrayKernelT<Traits> Poly;
typedef OpenMesh::TriMesh_ArrayKernelT<Traits> Tri;

} // namespace sgi_om

#endif
