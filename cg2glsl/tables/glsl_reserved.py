"""Names a Cg program may use that GLSL reserves.

Cg identifiers that are GLSL keywords, reserved words or built-in function
names are renamed (`input` -> `input_`): otherwise cgc-style output fails to
compile, or (for built-in function names) silently hides GLSL's own function.
Lists from the GLSL 4.60 and ESSL 3.20 specifications, section 3.6 / 3.7.
"""

KEYWORDS = set("""
attribute const uniform varying buffer shared coherent volatile restrict readonly writeonly
atomic_uint layout centroid flat smooth noperspective patch sample invariant precise break
continue do for while switch case default if else subroutine in out inout float double int
void bool true false lowp mediump highp precision discard return
mat2 mat3 mat4 dmat2 dmat3 dmat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4
dmat2x2 dmat2x3 dmat2x4 dmat3x2 dmat3x3 dmat3x4 dmat4x2 dmat4x3 dmat4x4
vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 dvec2 dvec3 dvec4 uint uvec2 uvec3 uvec4
sampler1D sampler2D sampler3D samplerCube sampler1DShadow sampler2DShadow samplerCubeShadow
sampler1DArray sampler2DArray sampler1DArrayShadow sampler2DArrayShadow isampler1D isampler2D
isampler3D isamplerCube isampler1DArray isampler2DArray usampler1D usampler2D usampler3D
usamplerCube usampler1DArray usampler2DArray sampler2DRect sampler2DRectShadow isampler2DRect
usampler2DRect samplerBuffer isamplerBuffer usamplerBuffer sampler2DMS isampler2DMS usampler2DMS
sampler2DMSArray isampler2DMSArray usampler2DMSArray samplerCubeArray samplerCubeArrayShadow
isamplerCubeArray usamplerCubeArray image1D iimage1D uimage1D image2D iimage2D uimage2D image3D
iimage3D uimage3D image2DRect iimage2DRect uimage2DRect imageCube iimageCube uimageCube
imageBuffer iimageBuffer uimageBuffer image1DArray iimage1DArray uimage1DArray image2DArray
iimage2DArray uimage2DArray imageCubeArray iimageCubeArray uimageCubeArray image2DMS iimage2DMS
uimage2DMS image2DMSArray iimage2DMSArray uimage2DMSArray struct samplerExternalOES
common partition active asm class union enum typedef template this resource goto inline noinline
public static extern external interface long short half fixed unsigned superp input output
hvec2 hvec3 hvec4 fvec2 fvec3 fvec4 sampler3DRect filter sizeof cast namespace using
""".split())

BUILTIN_FUNCTIONS = set("""
radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2
log2 sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp
mix step smoothstep isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat
fma frexp ldexp packUnorm2x16 packSnorm2x16 packUnorm4x8 packSnorm4x8 unpackUnorm2x16
unpackSnorm2x16 unpackUnorm4x8 unpackSnorm4x8 packHalf2x16 unpackHalf2x16 packDouble2x32
unpackDouble2x32 length distance dot cross normalize ftransform faceforward reflect refract
matrixCompMult outerProduct transpose determinant inverse lessThan lessThanEqual greaterThan
greaterThanEqual equal notEqual any all not uaddCarry usubBorrow umulExtended imulExtended
bitfieldExtract bitfieldInsert bitfieldReverse bitCount findLSB findMSB textureSize
textureQueryLod textureQueryLevels textureSamples texture textureProj textureLod textureOffset
texelFetch texelFetchOffset textureProjOffset textureLodOffset textureProjLod
textureProjLodOffset textureGrad textureGradOffset textureProjGrad textureProjGradOffset
textureGather textureGatherOffset textureGatherOffsets texture1D texture1DProj texture1DLod
texture1DProjLod texture2D texture2DProj texture2DLod texture2DProjLod texture3D texture3DProj
texture3DLod texture3DProjLod textureCube textureCubeLod shadow1D shadow2D shadow1DProj
shadow2DProj shadow1DLod shadow2DLod shadow1DProjLod shadow2DProjLod texture2DRect
texture2DRectProj dFdx dFdy fwidth interpolateAtCentroid interpolateAtSample
interpolateAtOffset noise1 noise2 noise3 noise4 EmitStreamVertex EndStreamPrimitive EmitVertex
EndPrimitive barrier memoryBarrier groupMemoryBarrier imageLoad imageStore atomicAdd main
""".split())

# glslang declares these for ES 3.20 (a user function of the name is a redeclaration error there)
GLSLANG_ES32_BUILTINS = {"average"}

RESERVED = KEYWORDS | BUILTIN_FUNCTIONS | GLSLANG_ES32_BUILTINS


def is_reserved(name: str) -> bool:
    # gl_ prefixes and double underscores are reserved for the implementation.
    return name in RESERVED or name.startswith("gl_") or "__" in name or name.startswith("cg_")
