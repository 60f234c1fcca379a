#include "studio/port_list.h"

#include <QDir>
#include <QFileInfo>

namespace ps {

QList<PortChoice> portChoices(const QList<FoundPort>& found, const QString& devDir) {
  QList<PortChoice> choices;
  const std::pair<const char*, PortRole> links[] = {{kDriveLinkName, PortRole::kDrive},
                                                    {kEncoderLinkName, PortRole::kEncoder}};
  for (const auto& [name, role] : links) {
    const QFileInfo link(QDir(devDir).filePath(QString::fromLatin1(name)));
    if (!link.exists()) continue;  // follows the link: a dangling one does not exist
    QString label = link.filePath();
    const QString target = link.canonicalFilePath();
    if (link.isSymLink() && !target.isEmpty()) label += QStringLiteral(" → ") + target;
    choices.push_back({link.filePath(), label, role});
  }
  for (const FoundPort& port : found) {
    QString label = port.location;
    if (!port.description.isEmpty()) label += QStringLiteral(" — ") + port.description;
    choices.push_back({port.location, label, PortRole::kNone});
  }
  return choices;
}

}  // namespace ps
