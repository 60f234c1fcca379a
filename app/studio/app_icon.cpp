#include "studio/app_icon.h"

#include <QPainter>
#include <QPixmap>
#include <QSvgRenderer>

namespace ps {

QImage renderAppIcon(int size) {
  QSvgRenderer svg(QStringLiteral(":/icons/positioner-studio.svg"));
  if (!svg.isValid()) return {};
  QImage image(size, size, QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::transparent);
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing);
  svg.render(&painter, QRectF(0, 0, size, size));
  return image;
}

QIcon appIcon() {
  QIcon icon;
  for (const int size : kAppIconSizes) icon.addPixmap(QPixmap::fromImage(renderAppIcon(size)));
  return icon;
}

}  // namespace ps
