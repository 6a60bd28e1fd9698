// The text of an OBJ, checked and prepared before assimp reads it (mesh_io.cpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace twin::internal {

// Refuses (InputError naming `file` and the line) what assimp 5.2.5 would misread or crash on:
// NUL bytes, vertices without 3 finite coordinates, elements with too few vertices, references
// that are not integers or out of range (OBJ indices: from 1, or negative back from the latest
// element).
void checkObj(const std::filesystem::path& file, const std::string& data);

// assimp 5.2.5 opens an mtllib it cannot read under the OBJ's own name with "mtl" for "obj", which
// in memory is the OBJ itself, and parses the OBJ as its material library: a texture statement
// (map_Kd, bump, norm) before any newmtl then writes through a null material (SEGV; found by
// fuzz/mesh_fuzz.cpp, the corpus keeps the input). Material libraries are never read anyway: the
// text returned has each mtllib statement (and its continuation lines) turned into a comment of
// the same length, so that assimp's line numbers stay ours; its file names are added to `listed`.
std::string withoutMaterialLibraries(const std::string& text, std::vector<std::string>& listed);

}  // namespace twin::internal
