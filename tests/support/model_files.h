#pragma once
// One triangle, (0,0,0) (1,0,0) (0,1,0), in each format flypath reads through Assimp besides
// OBJ and PLY, written as the programs that make them write it: binary STL (with a header that
// starts with "solid", as many exporters write it), ASCII STL, OFF, COLLADA, ASCII FBX and 3DS.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace flypath::testing {

inline void appendLittleEndian(std::string& out, std::uint64_t value, int bytes) {
    for (int k = 0; k < bytes; ++k) out += char((value >> (8 * k)) & 0xFF);
}

inline void appendFloats(std::string& out, std::initializer_list<float> values) {
    for (float v : values) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        appendLittleEndian(out, bits, 4);
    }
}

inline std::string binaryStlTriangle() {
    std::string out = "solid (but binary)";
    out.resize(80, ' ');
    appendLittleEndian(out, 1, 4);
    appendFloats(out, {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0});
    appendLittleEndian(out, 0, 2);
    return out;
}

inline std::string asciiStlTriangle() {
    return "solid tri\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
           "endloop\nendfacet\nendsolid tri\n";
}

inline std::string offTriangle() { return "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"; }

inline std::string colladaTriangle() {
    return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><up_axis>Y_UP</up_axis></asset>
  <library_geometries><geometry id="tri"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#tri"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

inline std::string fbxTriangle() {
    return "; FBX 7.4.0 project file\n"
           "FBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
           "Objects:  {\n"
           "\tGeometry: 1000, \"Geometry::tri\", \"Mesh\" {\n"
           "\t\tVertices: *9 {\n\t\t\ta: 0,0,0,1,0,0,0,1,0\n\t\t}\n"
           "\t\tPolygonVertexIndex: *3 {\n\t\t\ta: 0,1,-3\n\t\t}\n\t}\n"
           "\tModel: 2000, \"Model::tri\", \"Mesh\" {\n\t}\n}\n"
           "Connections:  {\n\tC: \"OO\",1000,2000\n\tC: \"OO\",2000,0\n}\n";
}

// A 3DS chunk: its id, its length (with the 6 header bytes) and its body.
inline std::string chunk3ds(std::uint16_t id, const std::string& body) {
    std::string out;
    appendLittleEndian(out, id, 2);
    appendLittleEndian(out, body.size() + 6, 4);
    return out + body;
}

inline std::string threeDsTriangle() {
    std::string vertices;
    appendLittleEndian(vertices, 3, 2);
    appendFloats(vertices, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    std::string faces;
    appendLittleEndian(faces, 1, 2);
    for (int corner : {0, 1, 2, 0}) appendLittleEndian(faces, std::uint64_t(corner), 2);
    const std::string mesh = chunk3ds(0x4100, chunk3ds(0x4110, vertices) + chunk3ds(0x4120, faces));
    std::string version;
    appendLittleEndian(version, 3, 4);
    return chunk3ds(0x4D4D, chunk3ds(0x0002, version) +
                                chunk3ds(0x3D3D, chunk3ds(0x4000, std::string("tri\0", 4) + mesh)));
}

inline void writeModelBytes(const std::filesystem::path& file, const std::string& bytes) {
    std::ofstream(file, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

}  // namespace flypath::testing
