# Code: the part catalog, the random generator and the data set format. Data: samples/data/
# (the catalog's meshes, the sample designs, the small shipped model).
add_subdirectory(catalog)
add_subdirectory(generator)
add_subdirectory(dataset)
