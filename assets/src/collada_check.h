#pragma once
// A COLLADA file's data arrays against the accessors that read them, checked before Assimp
// imports the file. Private to the assets module.
#include <string>
#include <vector>

#include "flypath/core/expected.h"

namespace flypath::collada {

// Every float_array, Name_array and IDREF_array must state its count as a whole number, and
// every accessor's reads (offset + (count - 1) * stride + its params) must fit in the array it
// names: Assimp 5.2 sizes an array by its count attribute ("0z" reads as 0) and reads through
// an accessor without a bounds check, so a short array crashed it (fuzz_formats).
Status checkArrays(const std::vector<unsigned char>& bytes, const std::string& fileLabel);

}  // namespace flypath::collada
