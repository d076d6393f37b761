#ifndef depvrBitmapFont_h
#define depvrBitmapFont_h

#include "depvrImageTypes.h"
#include <array>
#include <string>

namespace depvr
{
/** \brief Writes text in a 3x5 pixel font (digits, lower-case letters, a few signs; upper case is drawn
 * as lower case), each font pixel a scale x scale block, glyphs 4 * scale apart; (x, y) is the
 * top left. Used by the bench plot, the slice panel and the figures.
 * \ingroup depvrAnnotation
 * \sa TextWidth */
void
DrawText(PictureType * image, int x, int y, const std::string & text, const std::array<unsigned char, 3> & color,
         int scale = 2);

/** \brief Width in pixels of DrawText's text at the same scale.
 * \ingroup depvrAnnotation */
int
TextWidth(const std::string & text, int scale = 2);

} // namespace depvr

#endif
