#pragma once
// The application's icon, drawn from resources/icons/positioner-studio.svg (compiled in as
// ":/icons/positioner-studio.svg"): the studio's window icon, and the PNG sizes the package
// installs into the hicolor theme (app/icon-tool; docs/architecture.md, "Installation, packaging
// and versions").
#include <QIcon>
#include <QImage>
#include <array>

namespace ps {

inline constexpr std::array<int, 6> kAppIconSizes{16, 32, 48, 64, 128, 256};

// The icon at size × size pixels on a transparent background; a null image if the SVG is missing.
[[nodiscard]] QImage renderAppIcon(int size);
// Every size of kAppIconSizes.
[[nodiscard]] QIcon appIcon();

}  // namespace ps
