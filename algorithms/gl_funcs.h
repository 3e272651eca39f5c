/*
 * The OpenGL entry points nprbench uses, as one X-macro list.
 *
 * X(type, name): `type` is the glcorearb.h pointer typedef, `name` the
 * function without its "gl" prefix. gl.h turns the list into the dispatch
 * table `gl` (so code calls gl.DrawElements(...)), and gl.c into the loader
 * that fills it from the current backend's get-proc-address. Nothing in the
 * project calls a gl* symbol directly, so neither libOSMesa's nor libEGL's
 * exported symbols decide which driver a call reaches.
 *
 * Add a function here before using it.
 */
#define NPR_GL_FUNCS(X)                                                     \
    X(PFNGLGETERRORPROC, GetError)                                          \
    X(PFNGLGETSTRINGPROC, GetString)                                        \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                    \
    X(PFNGLENABLEPROC, Enable)                                              \
    X(PFNGLDISABLEPROC, Disable)                                            \
    X(PFNGLCULLFACEPROC, CullFace)                                          \
    X(PFNGLFRONTFACEPROC, FrontFace)                                        \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                        \
    X(PFNGLBLENDEQUATIONSEPARATEPROC, BlendEquationSeparate)                \
    X(PFNGLVIEWPORTPROC, Viewport)                                          \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                      \
    X(PFNGLCLEARDEPTHPROC, ClearDepth)                                      \
    X(PFNGLCLEARPROC, Clear)                                                \
    X(PFNGLFINISHPROC, Finish)                                              \
    X(PFNGLFLUSHPROC, Flush)                                                \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                    \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                      \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                      \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                      \
    X(PFNGLBUFFERDATAPROC, BufferData)                                      \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                            \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                      \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                            \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)            \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                    \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                                  \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                                      \
    X(PFNGLCREATESHADERPROC, CreateShader)                                  \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                  \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                  \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                    \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                          \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                  \
    X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)                      \
    X(PFNGLBINDFRAGDATALOCATIONPROC, BindFragDataLocation)                  \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                    \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                  \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                        \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                      \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                      \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                      \
    X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                          \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                          \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                            \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                      \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                            \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)            \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)              \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                            \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                          \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                    \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                          \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
    X(PFNGLFENCESYNCPROC, FenceSync)                                        \
    X(PFNGLCLIENTWAITSYNCPROC, ClientWaitSync)                              \
    X(PFNGLDELETESYNCPROC, DeleteSync)                                      \
    X(PFNGLGENQUERIESPROC, GenQueries)                                      \
    X(PFNGLDELETEQUERIESPROC, DeleteQueries)                                \
    X(PFNGLBEGINQUERYPROC, BeginQuery)                                      \
    X(PFNGLENDQUERYPROC, EndQuery)                                          \
    X(PFNGLGETQUERYOBJECTUI64VPROC, GetQueryObjectui64v)                    \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                        \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                        \
    X(PFNGLGENTEXTURESPROC, GenTextures)                                    \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                              \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                                    \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                \
    X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                \
    X(PFNGLTEXIMAGE1DPROC, TexImage1D)                                      \
    X(PFNGLTEXBUFFERPROC, TexBuffer)                                        \
    X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                                \
    X(PFNGLCOLORMASKPROC, ColorMask)                                        \
    X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                        \
    X(PFNGLISENABLEDPROC, IsEnabled)                                        \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                      \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                  \
    X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                                \
    X(PFNGLTEXIMAGE3DPROC, TexImage3D)                                      \
    X(PFNGLTEXSUBIMAGE3DPROC, TexSubImage3D)                                \
    X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap)                              \
    X(PFNGLUNIFORM1IVPROC, Uniform1iv)                                      \
    X(PFNGLUNIFORM4FPROC, Uniform4f)                                        \
    X(PFNGLGETACTIVEUNIFORMPROC, GetActiveUniform)                          \
    X(PFNGLUNIFORM1FVPROC, Uniform1fv)                                      \
    X(PFNGLUNIFORM2FVPROC, Uniform2fv)                                      \
    X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                      \
    X(PFNGLUNIFORM2IVPROC, Uniform2iv)                                      \
    X(PFNGLUNIFORM3IVPROC, Uniform3iv)                                      \
    X(PFNGLUNIFORM4IVPROC, Uniform4iv)                                      \
    X(PFNGLUNIFORM1UIVPROC, Uniform1uiv)                                    \
    X(PFNGLUNIFORM2UIVPROC, Uniform2uiv)                                    \
    X(PFNGLUNIFORM3UIVPROC, Uniform3uiv)                                    \
    X(PFNGLUNIFORM4UIVPROC, Uniform4uiv)                                    \
    X(PFNGLUNIFORMMATRIX2FVPROC, UniformMatrix2fv)
