# cagebench::render: off-screen images (OSMesa), no Bullet.
cagebench_library(render PUBLIC_DEPS cagebench_robots PRIVATE_DEPS PkgConfig::OSMESA)
