# Build-time code generation: every idl/**/*.idl goes through fastddsgen -typeobject
# into the build tree, then into one library, dynavoid_msgs. Nothing generated is
# committed.
file(GLOB_RECURSE DYNAVOID_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(GEN_SOURCES)
foreach(idl IN LISTS DYNAVOID_IDL_FILES)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${idl})
  get_filename_component(rel_dir ${rel} DIRECTORY)
  get_filename_component(stem ${idl} NAME_WE)
  set(out_dir ${GEN_DIR}/${rel_dir})
  if(rel_dir STREQUAL "")
    set(out_dir ${GEN_DIR})
  endif()
  set(outs ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx ${out_dir}/${stem}TypeObject.cxx
           ${out_dir}/${stem}.h ${out_dir}/${stem}PubSubTypes.h ${out_dir}/${stem}TypeObject.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${FASTDDSGEN} -typeobject -cs -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${out_dir} ${idl}
            > ${out_dir}/${stem}.fastddsgen.log
    DEPENDS ${idl} ${DYNAVOID_IDL_FILES}
    COMMENT "fastddsgen ${rel}"
    VERBATIM)
  list(APPEND GEN_SOURCES ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx
       ${out_dir}/${stem}TypeObject.cxx)
  if(rel_dir STREQUAL "")
    string(APPEND REGISTER_INCLUDES "#include \"${stem}TypeObject.h\"\n")
  else()
    string(APPEND REGISTER_INCLUDES "#include \"${rel_dir}/${stem}TypeObject.h\"\n")
  endif()
  string(APPEND REGISTER_CALLS "  register${stem}Types();\n")
endforeach()

# One function that registers every type's TypeObject (DESIGN.md 4a: the generated
# register<File>Types() runs lazily otherwise, and discovery would carry no type).
# It lives in its own translation unit because *TypeObject.h pulls in
# `using namespace eprosima::fastrtps::types`, which must never meet Eigen.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/register_types.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/register_types.cpp @ONLY)

add_library(dynavoid_msgs ${GEN_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/register_types.cpp)
# Generated headers include each other as "X.h" from their own folder and as
# "px4/X.h"-style relative paths from the IDL #include lines.
target_include_directories(dynavoid_msgs PUBLIC ${GEN_DIR} ${GEN_DIR}/px4
                                                ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_msgs PUBLIC fastrtps fastcdr)
# Generated code is not ours to keep warning-free.
target_compile_options(dynavoid_msgs PRIVATE -w)
