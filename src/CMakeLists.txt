# One static library per stage; each target_link_libraries line is an edge of the
# dependency graph in DESIGN.md. Data flows one way, top to bottom.
add_subdirectory(core)        # shared small types, error with location, random, TOML reading
add_subdirectory(scene)       # Object Compiler: scene TOML -> Environment   (GeographicLib)
add_subdirectory(sensor)      # Frame 4: tone image -> display image (presets used by flight/)
add_subdirectory(flight)      # flight path TOML -> FrameSpec per frame      (GeographicLib)
add_subdirectory(illuminate)  # DATBAS: Environment + Conditions -> tone per face
add_subdirectory(view)        # Frame 2: transform, clip, cull, priority list
add_subdirectory(scan)        # Frame 3: Video Assembler spans -> tone, depth, face id
add_subdirectory(raycast)     # Embree cross-check                           (Embree)
add_subdirectory(output)      # frames, manifest                             (OpenImageIO)
add_subdirectory(analysis)    # ground truth, target acquisition, MTF
add_subdirectory(app)         # verbs and the aeoss executable
